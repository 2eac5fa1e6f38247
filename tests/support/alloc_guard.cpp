#include "alloc_guard.hpp"

#include <Eigen/Core>
#include <cstdlib>
#include <new>

// glibc exports its allocator under these names; interposing malloc in the executable lets
// the counter see every allocation. Under AddressSanitizer the sanitizer owns malloc, so only
// operator new is counted there (Eigen's check still covers Eigen's allocations).
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {
thread_local std::size_t tAllocations = 0;
}

#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* malloc(std::size_t size) {
  ++tAllocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++tAllocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ++tAllocations;
  return __libc_realloc(p, size);
}
void free(void* p) {
  __libc_free(p);
}
}
#else
void* operator new(std::size_t size) {
  ++tAllocations;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
// The nothrow forms too (std::stable_sort's buffer uses them): replacing only some forms makes
// ASan report an alloc-dealloc mismatch between ours and its own.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++tAllocations;
  return std::malloc(size);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
#endif

namespace mimetic::test {

std::size_t threadAllocationCount() noexcept {
  return tAllocations;
}

AllocGuard::AllocGuard() noexcept : start_(tAllocations) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
}

AllocGuard::~AllocGuard() {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
}

std::size_t AllocGuard::allocations() const noexcept {
  return tAllocations - start_;
}

}  // namespace mimetic::test
