// GENDYN_PLACEMENT_FILLER + 1 bytes of code named GENDYN_PLACEMENT_NAME, linked between the
// kernel libraries by bench_placement_K so that each K puts the same code at other addresses and
// other distances from one another (bench/placement.cpp).
#define GENDYN_PLACEMENT_STR2(x) #x
#define GENDYN_PLACEMENT_STR(x) GENDYN_PLACEMENT_STR2(x)
extern "C" [[gnu::used, gnu::noinline]] void GENDYN_PLACEMENT_NAME() noexcept {
  asm volatile(".skip " GENDYN_PLACEMENT_STR(GENDYN_PLACEMENT_FILLER) " + 1, 0x90");
}
