// GENDYN_PLACEMENT_FILLER + 1 bytes of code, linked before the kernels by bench_placement_K so that
// each K puts the same kernel code at another address (bench/placement.cpp).
#define GENDYN_PLACEMENT_STR2(x) #x
#define GENDYN_PLACEMENT_STR(x) GENDYN_PLACEMENT_STR2(x)
extern "C" [[gnu::used, gnu::noinline]] void gendyn_placement_filler() noexcept {
  asm volatile(".skip " GENDYN_PLACEMENT_STR(GENDYN_PLACEMENT_FILLER) " + 1, 0x90");
}
