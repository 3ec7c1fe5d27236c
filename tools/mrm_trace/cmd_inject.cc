// SPDX-License-Identifier: Apache-2.0
// mrm-trace inject: send a plan's frames on a CAN interface at given SYNC
// counters (trace/inject_plan.h), for fault tests that must land at
// the same cycles on any host.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <thread>

#include "candump/candump.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/wire_format.h"
#include "hal/socketcan_port.h"
#include "hal/stop_signals.h"
#include "tools/mrm_trace/commands.h"
#include "trace/inject_plan.h"
#include "trace/trace_input.h"

namespace mrm::trace {

namespace {

std::atomic<bool>& g_stop = stop_flag();

bool send_retry(SocketCanPort* p, const CanFrame& f) {
  for (int i = 0; i < 2000; ++i) {  // a full queue is transient
    const CanTxResult r = p->hrt_send(f);
    if (r == CanTxResult::kOk) return true;
    if (r == CanTxResult::kError) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return false;
}

// The sent-injections log, written to LOG.tmp and renamed: a reader never
// sees half of it.
bool write_log(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace

int run_inject(const InjectArgs& a) {
  std::string text, error;
  if (!read_input(a.plan, &text, &error)) {
    std::fprintf(stderr, "mrm-trace inject: %s\n", error.c_str());
    return 2;
  }
  std::vector<Injection> plan;
  if (!parse_inject_plan(text, &plan, &error)) {
    std::fprintf(stderr, "mrm-trace inject: %s:%s\n", a.plan.c_str(), error.c_str());
    return 2;
  }
  if (plan.empty()) {
    std::fprintf(stderr, "mrm-trace inject: %s: no injection in the plan\n", a.plan.c_str());
    return 2;
  }
  SocketCanOptions o;
  o.fd_frames = true;
  o.rcvbuf_bytes = 8 << 20;  // room for a stall; drops are counted and printed
  auto port = SocketCanPort::open(a.iface.c_str(), o, &error);
  if (!port) {
    std::fprintf(stderr, "mrm-trace inject: %s\n", error.c_str());
    return 3;
  }
  // Only SYNC and the ids whose last frame a plan line uses: a light reader
  // keeps up with the bench.
  std::vector<CanFilter> filters{{wire::kSyncId, 0x7FF, false}};
  for (const Injection& inj : plan) {
    if (inj.kind != Injection::Kind::kLiteral)
      filters.push_back(
          {inj.source, inj.source > 0x7FF ? 0x1FFFFFFFu : 0x7FFu, inj.source > 0x7FF});
  }
  if (!port->set_filters(filters.data(), filters.size())) {
    std::fprintf(stderr, "mrm-trace inject: %s: cannot set the receive filters\n", a.iface.c_str());
    return 3;
  }
  install_stop_handlers();
  // The line a caller waits for before it starts the bench.
  std::fprintf(stderr, "mrm-trace inject: listening on %s: %zu injections, SYNC %u to %u\n",
               a.iface.c_str(), plan.size(), plan.front().sync, plan.back().sync);
  std::map<uint32_t, CanFrame> last_seen;
  std::string log;
  size_t next = 0;
  int failures = 0;
  const int64_t quiet_limit_ns = static_cast<int64_t>(a.timeout_s * 1e9);
  int64_t quiet_ns = 0;
  while (next < plan.size() && !g_stop.load()) {
    RxFrame rx;
    const CanRxResult r = port->hrt_receive(&rx, 100'000'000);
    if (r == CanRxResult::kError) {
      std::fprintf(stderr, "mrm-trace inject: %s: receive failed\n", a.iface.c_str());
      break;
    }
    if (r != CanRxResult::kFrame) {
      quiet_ns += 100'000'000;
      if (quiet_ns >= quiet_limit_ns) {
        std::fprintf(stderr, "mrm-trace inject: no SYNC for %.1f s on %s\n", a.timeout_s,
                     a.iface.c_str());
        break;
      }
      continue;
    }
    SyncMsg sync;
    if (classify(rx.frame.id).type != MessageType::kSync ||
        decode_sync(rx.frame, &sync) != DecodeResult::kOk) {
      last_seen[rx.frame.id] = rx.frame;
      continue;
    }
    quiet_ns = 0;
    for (; next < plan.size() && plan[next].sync <= sync.counter; ++next) {
      const Injection& inj = plan[next];
      auto it = last_seen.find(inj.source);
      CanFrame f;
      if (!injection_frame(inj, it == last_seen.end() ? nullptr : &it->second, &f)) {
        std::fprintf(stderr,
                     "mrm-trace inject: %s:%d: %s: no frame with data seen on %03X before "
                     "SYNC %u\n",
                     a.plan.c_str(), inj.line, inj.name.c_str(), inj.source, sync.counter);
        ++failures;
        continue;
      }
      if (!send_retry(port.get(), f)) {
        std::fprintf(stderr, "mrm-trace inject: %s: %s: send failed\n", a.iface.c_str(),
                     inj.name.c_str());
        ++failures;
        continue;
      }
      log += inj.name + " " + candump::format_frame(f) + " sync " + std::to_string(sync.counter) +
             "\n";
    }
  }
  const size_t sent = next - static_cast<size_t>(failures);  // reached, less the failed
  if (!a.log.empty() && !write_log(a.log, log)) {
    std::fprintf(stderr, "mrm-trace inject: cannot write %s: %s\n", a.log.c_str(),
                 std::strerror(errno));
    return 2;
  }
  std::fprintf(stderr,
               "mrm-trace inject: %zu of %zu injections sent, %d failed, %zu not reached "
               "(%llu frames dropped by the kernel)\n",
               sent, plan.size(), failures, plan.size() - next,
               static_cast<unsigned long long>(port->counters().rx_overflow));
  if (sent == plan.size()) return 0;
  return stop_signal() ? stop_exit_status() : 1;
}

}  // namespace mrm::trace
