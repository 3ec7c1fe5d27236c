// SPDX-License-Identifier: Apache-2.0
#include "hal/rt_setup.h"

#include <alloca.h>
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstring>
#include <utility>

namespace mrm {
namespace {

std::string errno_text(int err) {
  return std::string(strerror(err)) + " (errno " + std::to_string(err) + ")";
}

RtResult fail(std::string message) { return RtResult{false, std::move(message)}; }

void append(RtResult* total, const RtResult& step) {
  if (step.ok) return;
  total->ok = false;
  if (!total->message.empty()) total->message += '\n';
  total->message += step.message;
}

// Kept out of line so the alloca'd block really is below the caller's frame, and the
// writes cannot be optimised away.
__attribute__((noinline)) void touch_stack(size_t bytes) {
  volatile unsigned char* block = static_cast<volatile unsigned char*>(alloca(bytes));
  const long page = sysconf(_SC_PAGESIZE);
  for (size_t i = 0; i < bytes; i += static_cast<size_t>(page)) block[i] = 0;
  block[bytes - 1] = 0;
}

}  // namespace

RtResult lock_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return {};
  const int err = errno;
  std::string message = "mlockall(MCL_CURRENT|MCL_FUTURE): " + errno_text(err);
  if (err == ENOMEM || err == EPERM) {
    message +=
        ": RLIMIT_MEMLOCK is too low; allow it with `<user> - memlock unlimited` in "
        "/etc/security/limits.conf (log in again), LimitMEMLOCK=infinity in the systemd "
        "unit, or the CAP_IPC_LOCK capability";
  }
  return fail(message);
}

RtResult set_fifo_priority(int priority) {
  const int lo = sched_get_priority_min(SCHED_FIFO);
  const int hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    return fail("SCHED_FIFO priority " + std::to_string(priority) + " out of range " +
                std::to_string(lo) + ".." + std::to_string(hi));
  }
  sched_param param{};
  param.sched_priority = priority;
  // Returns the error number; it does not set errno.
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err == 0) return {};
  std::string message =
      "pthread_setschedparam(SCHED_FIFO, " + std::to_string(priority) + "): " + errno_text(err);
  if (err == EPERM) {
    message += ": allow real-time priorities with `<user> - rtprio " + std::to_string(hi) +
               "` in /etc/security/limits.conf (log in again), LimitRTPRIO=" + std::to_string(hi) +
               " in the systemd unit, or the CAP_SYS_NICE capability (in a container: "
               "--cap-add=SYS_NICE; under cgroup v1 also a cpu.rt_runtime_us budget)";
  }
  return fail(message);
}

RtResult pin_to_cpu(int cpu) {
  const long cpus = sysconf(_SC_NPROCESSORS_CONF);
  if (cpu < 0 || cpu >= CPU_SETSIZE) {
    return fail("CPU " + std::to_string(cpu) + " out of range 0.." + std::to_string(cpus - 1));
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof(set), &set) == 0) return {};
  const int err = errno;
  std::string message = "sched_setaffinity(CPU " + std::to_string(cpu) + "): " + errno_text(err);
  if (err == EINVAL) {
    message += ": CPU not online or not in this process's cpuset (this machine has " +
               std::to_string(cpus) + " CPUs; see `taskset -p $$` / isolcpus=)";
  }
  return fail(message);
}

RtResult prefault_stack(size_t kib) {
  if (kib == 0) return {};
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) return fail("pthread_getattr_np failed");
  void* stack_addr = nullptr;
  size_t stack_size = 0;
  pthread_attr_getstack(&attr, &stack_addr, &stack_size);
  pthread_attr_destroy(&attr);
  // What is left below this frame, minus a margin for touch_stack's own frame and callers.
  // The frame address, not a local's: a local may live elsewhere (AddressSanitizer's
  // detect_stack_use_after_return moves them to a heap "fake stack").
  const char* here = static_cast<const char*>(__builtin_frame_address(0));
  const char* bottom = static_cast<const char*>(stack_addr);
  const size_t margin = 16 * 1024;
  const size_t free_bytes =
      here > bottom + margin ? static_cast<size_t>(here - bottom) - margin : 0;
  const size_t bytes = kib * 1024;
  if (bytes > free_bytes) {
    return fail("prefault_stack(" + std::to_string(kib) + " KiB): only " +
                std::to_string(free_bytes / 1024) +
                " KiB of stack left; raise it (ulimit -s, or the thread's stack size)");
  }
  touch_stack(bytes);
  return {};
}

RtResult rt_setup(const RtOptions& options) {
  RtResult total;
  // Pin first so the pages are touched from the CPU that will use them; lock before
  // prefaulting so MCL_FUTURE covers the stack growth; raise priority last so a failure
  // in the slow steps above does not run at real-time priority.
  if (options.cpu >= 0) append(&total, pin_to_cpu(options.cpu));
  if (options.lock_memory) append(&total, lock_memory());
  if (options.prefault_stack_kib > 0) append(&total, prefault_stack(options.prefault_stack_kib));
  if (options.fifo_priority != 0) append(&total, set_fifo_priority(options.fifo_priority));
  return total;
}

}  // namespace mrm
