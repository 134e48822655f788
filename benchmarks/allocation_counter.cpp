// Counting replacements of the global operator new and of the C allocator. The benchmarks run on one
// thread, so the counters are relaxed atomics updated by load + store: no locked instruction on the
// allocation path of the peers, whose timings would otherwise carry the cost of the counting.
#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" {
// glibc's own allocator entry points, which the interposed functions below forward to.
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);
}

namespace {

std::atomic<std::uint64_t> operator_new_calls{0};
std::atomic<std::uint64_t> heap_calls{0};

void count(std::atomic<std::uint64_t>& counter) noexcept {
  counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

void* counted_new(std::size_t size) {
  count(operator_new_calls);
  if (void* pointer = std::malloc(size == 0 ? 1 : size)) return pointer;
  throw std::bad_alloc();
}

void* counted_aligned_new(std::size_t size, std::align_val_t alignment) {
  count(operator_new_calls);
  const auto align = static_cast<std::size_t>(alignment);
  if (void* pointer = aligned_alloc(align, (size + align - 1) / align * align)) return pointer;
  throw std::bad_alloc();
}

}  // namespace

extern "C" {

void* malloc(std::size_t size) {
  count(heap_calls);
  return __libc_malloc(size);
}

void* calloc(std::size_t count_, std::size_t size) {
  count(heap_calls);
  return __libc_calloc(count_, size);
}

void* realloc(void* pointer, std::size_t size) {
  count(heap_calls);
  return __libc_realloc(pointer, size);
}

void* memalign(std::size_t alignment, std::size_t size) {
  count(heap_calls);
  return __libc_memalign(alignment, size);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count(heap_calls);
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count(heap_calls);
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return 12;  // ENOMEM
  *out = pointer;
  return 0;
}

void free(void* pointer) { __libc_free(pointer); }

}  // extern "C"

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  count(operator_new_calls);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  count(operator_new_calls);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return counted_aligned_new(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return counted_aligned_new(size, alignment);
}
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete[](void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::align_val_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::align_val_t) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t, std::align_val_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::size_t, std::align_val_t) noexcept { std::free(pointer); }

namespace vamm::bench {

AllocationCount allocation_count() noexcept {
  return AllocationCount{operator_new_calls.load(std::memory_order_relaxed),
                         heap_calls.load(std::memory_order_relaxed)};
}

}  // namespace vamm::bench
