// Allocation counting at the C allocator (glibc: the __libc_* functions are the real allocator).
#include "alloc_count.hpp"

#include <atomic>
#include <cstddef>

namespace {
thread_local bool t_counting = false;
std::atomic<std::uint64_t> g_count{0};
void note() noexcept {
  if (t_counting) g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace test_support {
CountAllocations::CountAllocations() noexcept {
  g_count.store(0);
  t_counting = true;
}
CountAllocations::~CountAllocations() { t_counting = false; }
std::uint64_t CountAllocations::count() const noexcept { return g_count.load(); }
}  // namespace test_support

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t size) noexcept {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  note();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  note();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  note();
  return __libc_memalign(alignment, size);
}
}
