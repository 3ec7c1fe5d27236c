// SPDX-License-Identifier: Apache-2.0
// mrm-trace record / replay: a CAN interface to and from a candump log.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <thread>

#include "hal/socketcan_port.h"
#include "hal/stop_signals.h"
#include "tools/mrm_trace/commands.h"
#include "trace/trace_input.h"

namespace mrm::trace {

namespace {

std::atomic<bool>& g_stop = stop_flag();

int64_t now_ns(clockid_t c) {
  timespec ts;
  clock_gettime(c, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

int run_record(const RecordArgs& a) {
  SocketCanOptions o;
  o.fd_frames = a.fd;
  o.timestamps = true;
  // Room for a scheduler stall (user-mode Linux under load) instead of kernel
  // drops; drops that still happen are counted and printed.
  o.rcvbuf_bytes = 8 << 20;
  std::string error;
  auto port = SocketCanPort::open(a.iface.c_str(), o, &error);
  if (!port) {
    std::fprintf(stderr, "mrm-trace record: %s\n", error.c_str());
    return 3;
  }
  // Written to FILE.tmp and renamed when complete: a reader (canplayer, a test)
  // never sees half a log, and an aborted recording leaves no FILE behind.
  const std::string tmp = a.out + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "mrm-trace record: cannot create %s: %s\n", tmp.c_str(),
                 std::strerror(errno));
    return 2;
  }
  install_stop_handlers();
  const int64_t t_end =
      a.duration_s > 0 ? now_ns(CLOCK_MONOTONIC) + static_cast<int64_t>(a.duration_s * 1e9) : 0;
  candump::Entry e;
  e.iface = a.iface;
  e.frac_digits = 6;
  uint64_t frames = 0;
  const auto write_frame = [&](const RxFrame& rx) {
    const int64_t ts = rx.timestamp_ns ? rx.timestamp_ns : now_ns(CLOCK_REALTIME);
    e.sec = ts / 1'000'000'000;
    e.frac = static_cast<uint32_t>((ts % 1'000'000'000) / 1000);
    e.frame = rx.frame;
    e.fd_flags =
        (rx.frame.flags & CanFrame::kFlagFd)
            ? static_cast<uint8_t>(candump::kFdFdf |
                                   ((rx.frame.flags & CanFrame::kFlagBrs) ? candump::kFdBrs : 0))
            : 0;
    const std::string line = candump::format_line(e);
    std::fputs(line.c_str(), f);
    std::fputc('\n', f);
    ++frames;
  };
  const auto done = [&] { return a.count && frames >= a.count; };
  // The socket is bound: from here on no frame is missed. A script waits for this
  // line instead of sleeping before it sends.
  std::fprintf(stderr, "mrm-trace record: recording %s to %s\n", a.iface.c_str(), a.out.c_str());
  bool failed = false;
  while (!g_stop.load() && !done()) {
    const int64_t now = now_ns(CLOCK_MONOTONIC);
    if (t_end && now >= t_end) break;
    const int64_t wait = std::min<int64_t>(100'000'000, t_end ? t_end - now : 100'000'000);
    RxFrame rx;
    const CanRxResult r = port->hrt_receive(&rx, wait);
    if (r == CanRxResult::kError) {
      std::fprintf(stderr, "mrm-trace record: %s: receive failed\n", a.iface.c_str());
      failed = true;
      break;
    }
    if (r == CanRxResult::kFrame) write_frame(rx);
  }
  // Stopped by a signal or the duration: what the socket already holds was on the bus
  // before the stop, so it belongs in the log (a sender's last frames, queued while this
  // process was descheduled, were lost otherwise).
  for (RxFrame rx; !failed && !done() && port->hrt_receive(&rx, 0) == CanRxResult::kFrame;)
    write_frame(rx);
  const bool ok = std::fflush(f) == 0 && fsync(fileno(f)) == 0 && std::fclose(f) == 0;
  if (!ok || std::rename(tmp.c_str(), a.out.c_str()) != 0) {
    std::fprintf(stderr, "mrm-trace record: cannot write %s: %s\n", a.out.c_str(),
                 std::strerror(errno));
    std::remove(tmp.c_str());
    return 2;
  }
  const CanCounters c = port->counters();
  std::fprintf(stderr, "mrm-trace record: %llu frames to %s (%llu dropped by the kernel)\n",
               static_cast<unsigned long long>(frames), a.out.c_str(),
               static_cast<unsigned long long>(c.rx_overflow));
  return failed ? 3 : stop_signal() ? stop_exit_status() : 0;
}

int run_replay(const ReplayArgs& a) {
  std::string text, error;
  if (!read_input(a.file, &text, &error)) {
    std::fprintf(stderr, "mrm-trace replay: %s\n", error.c_str());
    return 2;
  }
  // canplayer's TX=LOG: frames logged on LOG go out on TX; with any map given,
  // frames of an unmapped interface are not sent.
  std::map<std::string, std::string> log_to_tx;
  for (const std::string& m : a.maps) {
    const size_t eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) {
      std::fprintf(stderr, "mrm-trace replay: --map %s: expected TX=LOG, e.g. vcan0=can0\n",
                   m.c_str());
      return 2;
    }
    log_to_tx[m.substr(eq + 1)] = m.substr(0, eq);
  }
  std::map<std::string, std::unique_ptr<SocketCanPort>> ports;
  auto port_for = [&](const std::string& tx) -> SocketCanPort* {
    auto it = ports.find(tx);
    if (it != ports.end()) return it->second.get();
    SocketCanOptions o;
    o.fd_frames = true;
    o.error_mask = 0;
    o.allow_error_frame_tx = false;
    auto p = SocketCanPort::open(tx.c_str(), o, &error);
    if (!p) {
      std::fprintf(stderr, "mrm-trace replay: %s\n", error.c_str());
      return nullptr;
    }
    return (ports[tx] = std::move(p)).get();
  };
  install_stop_handlers();
  bool first = true, failed = false;
  int64_t log0 = 0, wall0 = 0;
  uint64_t sent = 0, skipped = 0, dropped = 0;
  const WalkResult w = walk(text, [&](const candump::Entry& e, std::string_view) {
    if (failed || g_stop.load()) return;
    std::string tx = a.iface.empty() ? e.iface : a.iface;
    if (!log_to_tx.empty()) {
      auto it = log_to_tx.find(e.iface);
      if (it == log_to_tx.end()) {
        ++skipped;
        return;
      }
      tx = it->second;
    }
    if (e.frame.flags & CanFrame::kFlagError) {  // a log's error frames are not resent
      ++skipped;
      return;
    }
    SocketCanPort* p = port_for(tx);
    if (!p) {
      failed = true;
      return;
    }
    const int64_t t = e.timestamp_ns();
    if (first) {
      log0 = t;
      wall0 = now_ns(CLOCK_MONOTONIC);
      first = false;
    }
    if (!a.fast) {
      const int64_t due = wall0 + (t - log0);
      timespec ts{static_cast<time_t>(due / 1'000'000'000), static_cast<long>(due % 1'000'000'000)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR &&
             !g_stop.load()) {
      }
    }
    // vcan has no queue, a real netdev's is 10 frames: wait out a full queue
    // briefly (as fast as possible still means no frame lost on purpose).
    for (int i = 0;; ++i) {
      const CanTxResult r = p->hrt_send(e.frame);
      if (r == CanTxResult::kOk) {
        ++sent;
        break;
      }
      if (r == CanTxResult::kError || i >= 2000) {
        ++dropped;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  });
  if (!w.ok) {
    std::fprintf(stderr, "mrm-trace replay: %s:%d: %s\n", a.file.c_str(), w.error.line,
                 w.error.message.c_str());
    return 2;
  }
  if (failed) return 3;
  std::fprintf(stderr, "mrm-trace replay: %llu frames sent, %llu skipped, %llu dropped\n",
               static_cast<unsigned long long>(sent), static_cast<unsigned long long>(skipped),
               static_cast<unsigned long long>(dropped));
  return dropped ? 1 : stop_signal() ? stop_exit_status() : 0;
}

}  // namespace mrm::trace
