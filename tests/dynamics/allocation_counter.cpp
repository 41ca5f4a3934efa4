#include "tests/dynamics/allocation_counter.hpp"

#include <atomic>
#include <cstddef>

// Under AddressSanitizer malloc belongs to ASan: a second interposer would hand ASan's free()
// blocks it never allocated. ASan's allocation hooks count the same calls instead.
#if defined(__SANITIZE_ADDRESS__)
#define DYSON_COUNT_WITH_SANITIZER_HOOKS 1
// From compiler-rt's <sanitizer/allocator_interface.h>, which GCC does not install.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

#if !DYSON_COUNT_WITH_SANITIZER_HOOKS
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

#if DYSON_COUNT_WITH_SANITIZER_HOOKS
namespace {
void on_malloc(const volatile void*, std::size_t) {
  count();
}
void on_free(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#else
extern "C" {
void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  count();
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  count();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
}
#endif

namespace dyson::dynamics::testing {

AllocationCounter::AllocationCounter() {
  g_allocations = 0;
  g_counting = true;
}

AllocationCounter::~AllocationCounter() {
  g_counting = false;
}

long AllocationCounter::count() const {
  return g_allocations.load();
}

}  // namespace dyson::dynamics::testing
