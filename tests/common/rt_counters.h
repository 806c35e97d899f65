#pragma once
// Counts, per thread, what real-time code must never do: heap allocation
// (malloc, calloc, realloc and the aligned forms are interposed, forwarding
// to glibc's __libc_* entry points, so C libraries such as SUNDIALS count
// too; the global operator new is replaced and allocates through malloc) and
// mutex locks (pthread_mutex_lock,
// pthread_mutex_trylock and the rwlock locks are interposed: the test
// executable's definitions win over libc's for every caller, static
// libraries, libstdc++'s std::mutex and the middleware included, and forward
// to the real ones found with dlsym(RTLD_NEXT)). Include this header in
// exactly one translation unit of a test executable.
#include <dlfcn.h>
#include <pthread.h>

#include <cstdlib>
#include <new>

// Under AddressSanitizer or ThreadSanitizer (scripts/sanitize.sh) the
// sanitizer owns malloc and the pthread locks (its interceptors must see
// them), so only operator new is counted there; the normal build counts all.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RT_COUNTERS_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RT_COUNTERS_SANITIZED 1
#endif
#endif

namespace rt_counters {
#ifdef RT_COUNTERS_SANITIZED
inline constexpr bool kCountsMallocAndLocks = false;
#else
inline constexpr bool kCountsMallocAndLocks = true;
#endif
inline thread_local long long t_allocs = 0;
inline thread_local long long t_locks = 0;

// The real function, looked up once (a benign race: every thread finds the
// same address). No function-local static: its guard could itself lock.
template <typename F>
F Real(F* slot, const char* name) {
  F f = __atomic_load_n(slot, __ATOMIC_ACQUIRE);
  if (!f) {
    f = reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
    __atomic_store_n(slot, f, __ATOMIC_RELEASE);
  }
  return f;
}
inline int (*real_mutex_lock)(pthread_mutex_t*) = nullptr;
inline int (*real_mutex_trylock)(pthread_mutex_t*) = nullptr;
inline int (*real_rdlock)(pthread_rwlock_t*) = nullptr;
inline int (*real_wrlock)(pthread_rwlock_t*) = nullptr;
}  // namespace rt_counters

#ifndef RT_COUNTERS_SANITIZED
extern "C" {
void* __libc_malloc(size_t) noexcept;
void* __libc_calloc(size_t, size_t) noexcept;
void* __libc_realloc(void*, size_t) noexcept;
void* __libc_memalign(size_t, size_t) noexcept;

void* malloc(size_t n) noexcept {
  ++rt_counters::t_allocs;
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t m) noexcept {
  ++rt_counters::t_allocs;
  return __libc_calloc(n, m);
}
void* realloc(void* p, size_t n) noexcept {
  ++rt_counters::t_allocs;
  return __libc_realloc(p, n);
}
void* aligned_alloc(size_t a, size_t n) noexcept {
  ++rt_counters::t_allocs;
  return __libc_memalign(a, n);
}
void* memalign(size_t a, size_t n) noexcept {
  ++rt_counters::t_allocs;
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, size_t a, size_t n) noexcept {
  ++rt_counters::t_allocs;
  void* p = __libc_memalign(a, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#endif  // RT_COUNTERS_SANITIZED

#ifdef RT_COUNTERS_SANITIZED
#define RT_COUNT_NEW ++rt_counters::t_allocs
#else
#define RT_COUNT_NEW (void)0  // counted in malloc
#endif
void* operator new(std::size_t n) {
  RT_COUNT_NEW;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  RT_COUNT_NEW;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  RT_COUNT_NEW;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  RT_COUNT_NEW;
  return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#ifndef RT_COUNTERS_SANITIZED
extern "C" {
int pthread_mutex_lock(pthread_mutex_t* m) {
  ++rt_counters::t_locks;
  return rt_counters::Real(&rt_counters::real_mutex_lock, "pthread_mutex_lock")(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) {
  ++rt_counters::t_locks;
  return rt_counters::Real(&rt_counters::real_mutex_trylock, "pthread_mutex_trylock")(m);
}
int pthread_rwlock_rdlock(pthread_rwlock_t* l) {
  ++rt_counters::t_locks;
  return rt_counters::Real(&rt_counters::real_rdlock, "pthread_rwlock_rdlock")(l);
}
int pthread_rwlock_wrlock(pthread_rwlock_t* l) {
  ++rt_counters::t_locks;
  return rt_counters::Real(&rt_counters::real_wrlock, "pthread_rwlock_wrlock")(l);
}
}
#endif  // RT_COUNTERS_SANITIZED
