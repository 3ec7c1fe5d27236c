// SPDX-License-Identifier: Apache-2.0
#include "hal/stop_signals.h"

namespace mrm {

namespace {
constexpr int kStop[] = {SIGHUP, SIGINT, SIGTERM};
std::atomic<bool> g_flag{false};
std::atomic<int> g_signal{0};

std::atomic<bool> g_peer_ended{false};

void on_stop(int sig) { note_stop_signal(sig); }
void on_peer_ended(int) { g_peer_ended.store(true); }
}  // namespace

void install_peer_ended_handler() {
  struct sigaction sa = {};
  sa.sa_handler = on_peer_ended;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGUSR1, &sa, nullptr);
}

std::atomic<bool>& peer_ended_flag() { return g_peer_ended; }

void note_stop_signal(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);
  g_flag.store(true);
}

void install_stop_handlers() {
  struct sigaction sa = {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a wait in progress returns EINTR
  for (int sig : kStop) sigaction(sig, &sa, nullptr);
}

void add_stop_signals(sigset_t* set) {
  for (int sig : kStop) sigaddset(set, sig);
}

bool is_stop_signal(int sig) { return sig == SIGHUP || sig == SIGINT || sig == SIGTERM; }

std::atomic<bool>& stop_flag() { return g_flag; }

int stop_signal() { return g_signal.load(); }

int stop_exit_status() { return 128 + g_signal.load(); }

const char* stop_signal_name() {
  switch (g_signal.load()) {
    case SIGHUP:
      return "SIGHUP";
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "signal";
  }
}

}  // namespace mrm
