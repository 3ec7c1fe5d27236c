// SPDX-License-Identifier: Apache-2.0
// The calling thread's write system calls so far, from the kernel's own
// per-task I/O accounting (/proc/thread-self/io, `syscw`); -1 when the kernel
// does not provide it. The no-I/O tests (tests/*/no_alloc) take it before and after a
// region: a difference of 0 says the thread wrote nothing.
#ifndef MRM_TESTS_SUPPORT_THREAD_IO_H_
#define MRM_TESTS_SUPPORT_THREAD_IO_H_

#include <cstdio>
#include <cstring>

namespace mrm::test {

inline long long ThreadSyscw() {
  std::FILE* f = std::fopen("/proc/thread-self/io", "r");
  if (!f) return -1;
  char key[64];
  long long v = 0, out = -1;
  while (std::fscanf(f, "%63s %lld", key, &v) == 2) {
    if (std::strcmp(key, "syscw:") == 0) out = v;
  }
  std::fclose(f);
  return out;
}

}  // namespace mrm::test

#endif  // MRM_TESTS_SUPPORT_THREAD_IO_H_
