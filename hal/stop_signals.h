// SPDX-License-Identifier: Apache-2.0
// SIGHUP, SIGINT and SIGTERM ask every long-running program to stop, alike:
// it leaves safely (a joint's torque-off frame, its stats) and exits with
// 128 + the signal (the shell's convention: 129, 130, 143). Either a handler
// records the signal (install_stop_handlers: no SA_RESTART, so a blocking
// wait returns EINTR), or a program that takes signals on a thread of its own
// (sigtimedwait) adds them to its set and records what it took.
#pragma once

#include <atomic>
#include <csignal>

namespace mrm {

// Installs the handler for the three signals.
void install_stop_handlers();

// Adds the three signals to a set (for sigtimedwait on a signal thread).
void add_stop_signals(sigset_t* set);

// True for SIGHUP, SIGINT and SIGTERM.
bool is_stop_signal(int sig);

// Records a stop signal (async-signal-safe: two lock-free atomic stores).
void note_stop_signal(int sig);

// The flag the loops poll; set by the first stop signal.
std::atomic<bool>& stop_flag();

// The first stop signal taken, 0 if none.
int stop_signal();

// 128 + stop_signal() (the shell's status of a process the signal ended).
int stop_exit_status();

// "SIGTERM", "SIGINT", "SIGHUP" (or "signal").
const char* stop_signal_name();

// SIGUSR1 says "the peer you follow has ended, after its work" (mrm-lab
// tells mrm-sim --modules-only that mrm-master exited 0): a flag, not a
// stop. The handler is installed without SA_RESTART, like the stop handlers.
void install_peer_ended_handler();
std::atomic<bool>& peer_ended_flag();

}  // namespace mrm
