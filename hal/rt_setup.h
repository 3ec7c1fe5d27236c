// SPDX-License-Identifier: Apache-2.0
// Real-time setup of a joint process, called once before the control loop starts: lock
// memory, run the calling thread SCHED_FIFO on one CPU, pre-fault its stack. Nothing here
// throws; each step says in `message` what failed, the errno, and how to grant what was
// missing (limits.conf, systemd unit settings, capabilities).
//
// Setup time only: these calls allocate (the message) and may take milliseconds.
#pragma once

#include <cstddef>
#include <string>

namespace mrm {

struct RtResult {
  bool ok = true;
  std::string message;  // empty on success; one line per failed step otherwise
};

struct RtOptions {
  bool lock_memory = true;        // mlockall(MCL_CURRENT | MCL_FUTURE)
  int fifo_priority = 0;          // SCHED_FIFO priority 1..99 for the calling thread; 0 = keep
  int cpu = -1;                   // pin the calling thread to this CPU; -1 = keep
  size_t prefault_stack_kib = 0;  // touch this much of the calling thread's stack; 0 = skip
};

// No page faults later: everything mapped now and later stays resident.
RtResult lock_memory();
// The calling thread runs SCHED_FIFO at `priority` (pthread_setschedparam).
RtResult set_fifo_priority(int priority);
// The calling thread runs on `cpu` only (sched_setaffinity).
RtResult pin_to_cpu(int cpu);
// Touches `kib` KiB below the current stack frame so those pages are mapped (and, after
// lock_memory, locked) before the loop needs them. Fails if the stack is smaller.
RtResult prefault_stack(size_t kib);

// All of the above that `options` asks for, in the order that makes sense (pin, lock,
// prefault, then priority). Every step runs even if an earlier one failed; ok is true only
// if all succeeded, and message lists every failure.
RtResult rt_setup(const RtOptions& options);

}  // namespace mrm
