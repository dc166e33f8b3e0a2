#include "alloc_guard.hpp"

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TQ_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TQ_SANITIZED 1
#endif
#endif

namespace {
thread_local bool g_armed = false;
thread_local std::uint64_t g_count = 0;
inline void note() noexcept {
  if (g_armed) ++g_count;
}
}  // namespace

namespace tissueq::test {
void alloc_guard_arm() noexcept {
  g_count = 0;
  g_armed = true;
}
std::uint64_t alloc_guard_disarm() noexcept {
  g_armed = false;
  return g_count;
}
std::uint64_t alloc_guard_count() noexcept {
  return g_count;
}
bool alloc_guard_sees_malloc() noexcept {
#ifdef TQ_SANITIZED
  return false;
#else
  return true;
#endif
}
}  // namespace tissueq::test

#ifndef TQ_SANITIZED
// glibc's own entry points, so that the interposed malloc family can forward.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);
extern "C" void* __libc_memalign(std::size_t, std::size_t);

extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) {
  __libc_free(p);
}
// cv::Mat and other aligned buffers come through these.
extern "C" int posix_memalign(void** out, std::size_t align, std::size_t n) {
  note();
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return 22;  // EINVAL
  void* p = __libc_memalign(align, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
extern "C" void* aligned_alloc(std::size_t align, std::size_t n) {
  note();
  return __libc_memalign(align, n);
}
extern "C" void* memalign(std::size_t align, std::size_t n) {
  note();
  return __libc_memalign(align, n);
}

namespace {
void* raw_new(std::size_t n) {
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* raw_new_aligned(std::size_t n, std::align_val_t al) {
  void* p = __libc_memalign(static_cast<std::size_t>(al), n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace
#else
namespace {
void* raw_new(std::size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* raw_new_aligned(std::size_t n, std::align_val_t al) {
  const std::size_t a = static_cast<std::size_t>(al);
  void* p = std::aligned_alloc(a, (n + a - 1) / a * a);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace
#endif

// operator new: count (the malloc it calls is __libc_malloc, not counted twice).
void* operator new(std::size_t n) {
  note();
  return raw_new(n);
}
void* operator new[](std::size_t n) {
  note();
  return raw_new(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  try {
    return raw_new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note();
  try {
    return raw_new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t al) {
  note();
  return raw_new_aligned(n, al);
}
void* operator new[](std::size_t n, std::align_val_t al) {
  note();
  return raw_new_aligned(n, al);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
