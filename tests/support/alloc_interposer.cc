// SPDX-License-Identifier: Apache-2.0
// The interposer behind alloc_interposer.h. It must be linked as an object
// (mrm_test_alloc_interposer is an OBJECT library): from a static archive the
// linker would take libc's malloc and never pull this file in.
#include "tests/support/alloc_interposer.h"

#include <dlfcn.h>
#include <pthread.h>

#include <cstddef>
#include <new>

namespace {
// Constant-initialised thread_locals: no TLS constructor runs inside malloc.
thread_local bool t_armed = false;
thread_local long t_c_alloc = 0;
thread_local long t_new_delete = 0;
thread_local long t_mutex = 0;

inline void CountC() noexcept {
  if (t_armed) ++t_c_alloc;
}
inline void CountNew() noexcept {
  if (t_armed) ++t_new_delete;
}

using MutexFn = int (*)(pthread_mutex_t*);
MutexFn RealMutex(const char* name) { return reinterpret_cast<MutexFn>(dlsym(RTLD_NEXT, name)); }
}  // namespace

namespace mrm::test {

void* volatile g_alloc_sink = nullptr;

AllocScope::AllocScope() noexcept {
  t_c_alloc = 0;
  t_new_delete = 0;
  t_mutex = 0;
  t_armed = true;
}
AllocScope::~AllocScope() { Disarm(); }
void AllocScope::Disarm() noexcept { t_armed = false; }
AllocCounts AllocScope::counts() const noexcept {
  AllocCounts c;
  c.c_alloc = t_c_alloc;
  c.new_delete = t_new_delete;
  c.mutex = t_mutex;
  return c;
}

AllocCounts CountADeliberateNew() noexcept {
  AllocCounts c;
  {
    AllocScope armed;
    g_alloc_sink = new int(1);
    delete static_cast<int*>(g_alloc_sink);
    armed.Disarm();
    c = armed.counts();
  }
  g_alloc_sink = nullptr;
  return c;
}

}  // namespace mrm::test

extern "C" {
// glibc's real allocator, exported under these names.
void* __libc_malloc(size_t n);
void __libc_free(void* p);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t n);
void* __libc_memalign(size_t alignment, size_t n);

void* malloc(size_t n) noexcept {
  CountC();
  return __libc_malloc(n);
}
void free(void* p) noexcept {
  CountC();
  __libc_free(p);
}
void* calloc(size_t n, size_t size) noexcept {
  CountC();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) noexcept {
  CountC();
  return __libc_realloc(p, n);
}
void* aligned_alloc(size_t alignment, size_t n) noexcept {
  CountC();
  return __libc_memalign(alignment, n);
}
void* memalign(size_t alignment, size_t n) noexcept {
  CountC();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, size_t alignment, size_t n) noexcept {
  CountC();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
int pthread_mutex_lock(pthread_mutex_t* m) noexcept {
  static const MutexFn real = RealMutex("pthread_mutex_lock");
  if (t_armed) ++t_mutex;
  return real(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) noexcept {
  static const MutexFn real = RealMutex("pthread_mutex_trylock");
  if (t_armed) ++t_mutex;
  return real(m);
}
}  // extern "C"

namespace {
void* NewImpl(size_t n) {
  CountNew();
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* NewAlignedImpl(size_t n, std::align_val_t a) {
  CountNew();
  void* p = __libc_memalign(static_cast<size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* NewNothrowImpl(size_t n) noexcept {
  CountNew();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* NewAlignedNothrowImpl(size_t n, std::align_val_t a) noexcept {
  CountNew();
  return __libc_memalign(static_cast<size_t>(a), n == 0 ? 1 : n);
}
void DeleteImpl(void* p) noexcept {
  CountNew();
  __libc_free(p);
}
}  // namespace

void* operator new(size_t n) { return NewImpl(n); }
void* operator new[](size_t n) { return NewImpl(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return NewNothrowImpl(n); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return NewNothrowImpl(n); }
void* operator new(size_t n, std::align_val_t a) { return NewAlignedImpl(n, a); }
void* operator new[](size_t n, std::align_val_t a) { return NewAlignedImpl(n, a); }
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return NewAlignedNothrowImpl(n, a);
}
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return NewAlignedNothrowImpl(n, a);
}
void operator delete(void* p) noexcept { DeleteImpl(p); }
void operator delete[](void* p) noexcept { DeleteImpl(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { DeleteImpl(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { DeleteImpl(p); }
void operator delete(void* p, size_t) noexcept { DeleteImpl(p); }
void operator delete[](void* p, size_t) noexcept { DeleteImpl(p); }
void operator delete(void* p, std::align_val_t) noexcept { DeleteImpl(p); }
void operator delete[](void* p, std::align_val_t) noexcept { DeleteImpl(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { DeleteImpl(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { DeleteImpl(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { DeleteImpl(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { DeleteImpl(p); }
