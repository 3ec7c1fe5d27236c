// SPDX-License-Identifier: Apache-2.0
// One allocation interposer for every no-allocation test.
//
// Linking the OBJECT library mrm_test_alloc_interposer into a test binary
// replaces, for the whole process, the C allocator (malloc, free, calloc,
// realloc, aligned_alloc, posix_memalign, memalign), every replaceable
// operator new/delete (plain, array, nothrow, aligned, sized) and
// pthread_mutex_lock/trylock. Each call is forwarded to glibc and, when the
// calling thread is armed, counted for that thread.
//
// A thread arms itself with an AllocScope. Counting is per thread: calls from
// other threads (gtest, a simulator thread, a reporter) never count. Read the
// counts after Disarm(), before any EXPECT (a failing EXPECT allocates).
#ifndef MRM_TESTS_SUPPORT_ALLOC_INTERPOSER_H_
#define MRM_TESTS_SUPPORT_ALLOC_INTERPOSER_H_

namespace mrm::test {

// What the armed thread called while its scope was armed.
struct AllocCounts {
  long c_alloc = 0;     // malloc family, free included
  long new_delete = 0;  // operator new/delete, every variant
  long mutex = 0;       // pthread_mutex_lock / pthread_mutex_trylock
};

// Zeroes the calling thread's counts and arms it; disarms on destruction.
// Not nestable; counts() reports the calling thread, so use one scope on the
// thread that created it.
class AllocScope {
 public:
  AllocScope() noexcept;
  ~AllocScope();
  AllocScope(const AllocScope&) = delete;
  AllocScope& operator=(const AllocScope&) = delete;

  // Stops counting; the counts so far are kept.
  void Disarm() noexcept;
  AllocCounts counts() const noexcept;
};

// What an armed scope counts around one new and one delete: a test binary's
// proof that its zero counts can fail (the interposer is linked and counts).
AllocCounts CountADeliberateNew() noexcept;

// Store allocations here to keep the compiler from eliding new/delete pairs.
extern void* volatile g_alloc_sink;

}  // namespace mrm::test

#endif  // MRM_TESTS_SUPPORT_ALLOC_INTERPOSER_H_
