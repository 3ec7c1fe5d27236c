// SPDX-License-Identifier: Apache-2.0
// mrm-trace busload: load of a trace, and the joints a bus carries.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "bench_config/bench_loader.h"
#include "firmware/protocol/codec.h"
#include "tools/mrm_trace/commands.h"
#include "trace/busload.h"
#include "trace/trace_input.h"

namespace mrm::trace {

namespace {

void print_config(const BusloadArgs& a, const BusRates& r) {
  for (bool fd : {false, true}) {
    BusConfig c;
    c.rate_hz = a.rate_hz;
    c.status_hz = a.status_hz;
    c.fd = fd;
    std::printf(
        "%s at %.0f Hz (SYNC 4 B + per joint SENSOR 8 B + COMMAND 5 B, STATUS 8 B + "
        "HEARTBEAT 1 B at %.0f Hz):\n",
        fd ? "CAN FD with BRS" : "classic CAN", a.rate_hz, a.status_hz);
    if (fd) {
      std::printf("  bit rates %.0f / %.0f bit/s (arbitration / data)\n", r.nominal_bps,
                  r.fd_data_bps);
    } else {
      std::printf("  bit rate %.0f bit/s\n", r.nominal_bps);
    }
    std::printf("  %6s %14s %10s\n", "joints", "us per cycle", "load");
    const int shown = a.joints > 0 ? a.joints : 0;
    const int best = max_joints(c, r, a.limit);
    const int top = std::max({shown, best + 1, 1});
    for (int n = 1; n <= top; ++n) {
      if (a.joints > 0 && n != a.joints && n != best && n != best + 1) continue;
      c.joints = n;
      const ConfigLoad l = config_load(c, r);
      std::printf("  %6d %14.1f %9.1f%%%s\n", n, l.seconds_per_cycle * 1e6, 100.0 * l.load,
                  l.load > 1.0 ? "  does not fit" : (l.load > a.limit ? "  above the limit" : ""));
    }
    std::printf("  => at most %d joint(s) at %.0f Hz within %.0f%% load\n\n", best, a.rate_hz,
                100.0 * a.limit);
  }
}

// --config: the bench's buses, classic and FD, against its load limit.
int print_bench_plan(const std::string& path) {
  sim::BenchConfig bench;
  std::string error;
  if (!config::load_bench(path, &bench, &error)) {
    std::fprintf(stderr, "mrm-trace busload: %s\n", error.c_str());
    return 2;
  }
  const BenchBusPlan p = plan_bench_bus(bench);
  const bool fd = p.format == wire::BusFormat::kFd;
  std::printf(
      "%s: %d joints at %.0f Hz (STATUS + HEARTBEAT at %.0f Hz), bus format %s, %.0f / %.0f "
      "bit/s (nominal / FD data), load limit %.0f%%, worst-case stuffing\n",
      path.c_str(), bench.plant.n, p.rate_hz, p.status_hz,
      fd ? (p.authenticated ? "fd (authenticated)" : "fd") : "classic", p.rates.nominal_bps,
      p.rates.fd_data_bps, 100.0 * p.limit);
  std::printf("  %-10s %6s %14s %9s %14s %9s\n", "bus", "joints", "classic us/cyc", "classic",
              "FD us/cyc", "FD");
  for (const BusLoadRow& b : p.buses) {
    std::printf("  %-10s %6d %14.1f %8.1f%% %14.1f %8.1f%%  %s\n",
                b.interface.empty() ? "(one bus)" : b.interface.c_str(), b.joints,
                b.classic.seconds_per_cycle * 1e6, 100.0 * b.classic.load,
                b.fd.seconds_per_cycle * 1e6, 100.0 * b.fd.load,
                b.fits ? (fd ? "fits (fd)" : "fits (classic)")
                       : (fd ? "DOES NOT FIT (fd)" : "DOES NOT FIT (classic)"));
  }
  std::printf(
      "  => one bus carries at most %d joint(s) classic, %d joint(s) CAN FD at %.0f Hz "
      "within %.0f%% load\n",
      p.max_classic, p.max_fd, p.rate_hz, 100.0 * p.limit);
  const JointCycleFd j = joint_cycle_fd(p.rates);
  std::printf(
      "  FD per joint-cycle (SENSOR %d + COMMAND %d signal bits): %.1f us; minimum for the "
      "data: %.1f us as two frames with unpadded data fields (ratio %.3f), %.1f us as bare "
      "bits at the data rate (ratio %.2f)\n",
      j.sensor_bits, j.command_bits, j.layout_s * 1e6, j.two_frames_s * 1e6,
      j.layout_s / j.two_frames_s, j.bits_only_s * 1e6, j.layout_s / j.bits_only_s);
  if (!p.fits) {
    for (const BusLoadRow& b : p.buses) {
      if (b.fits) continue;
      const double load = fd ? b.fd.load : b.classic.load;
      const int most = fd ? p.max_fd : p.max_classic;
      std::fprintf(stderr,
                   "mrm-trace busload: WARNING: %s: bus %s: %d joints load it %.1f%% as %s "
                   "frames, above the limit %.0f%% (at most %d per bus): %s\n",
                   path.c_str(), b.interface.empty() ? "(one bus)" : b.interface.c_str(), b.joints,
                   100.0 * load, fd ? "FD" : "classic", 100.0 * p.limit, most,
                   !fd && b.joints <= p.max_fd ? "use bus.format fd"
                                               : "spread the joints over more buses (bus.buses)");
    }
    return 1;
  }
  return 0;
}

}  // namespace

int run_busload(const BusloadArgs& a) {
  const BusRates r{a.bitrate, a.fd_data_bitrate};
  if (!a.config.empty()) return print_bench_plan(a.config);
  if (a.file.empty()) {
    print_config(a, r);
    return 0;
  }
  std::string text, error;
  if (!read_input(a.file, &text, &error)) {
    std::fprintf(stderr, "mrm-trace busload: %s\n", error.c_str());
    return 2;
  }
  struct PerType {
    uint64_t frames = 0;
    double seconds = 0.0;
  } per[8];
  double total = 0.0, window_busy = 0.0, peak = 0.0;
  // Per control cycle (from one SYNC to the next): the load of this traffic
  // at the bench's rate, whatever the recorder's clock did (a lock-step run
  // on vcan takes milliseconds of wall time per cycle).
  uint64_t syncs = 0;
  double cycle_busy = 0.0, cycle_total = 0.0, cycle_max = 0.0;
  int64_t t0 = 0, t_last = 0, window_start = 0;
  bool first = true;
  const int64_t window_ns = static_cast<int64_t>(a.window_s * 1e9);
  uint64_t frames = 0;
  const WalkResult w = walk(text, [&](const candump::Entry& e, std::string_view) {
    const int64_t t = e.timestamp_ns();
    if (first) {
      t0 = window_start = t;
      first = false;
    }
    while (t - window_start >= window_ns) {  // close full windows (empty ones count as 0)
      peak = std::max(peak, window_busy / a.window_s);
      window_busy = 0.0;
      window_start += window_ns;
    }
    t_last = t;
    const double s = worst_case_bits(e.frame).seconds(r);
    const bool plain =
        !(e.frame.flags & (CanFrame::kFlagExtended | CanFrame::kFlagError | CanFrame::kFlagRemote));
    const MessageType type = plain ? classify(e.frame.id).type : MessageType::kUnknown;
    if (type == MessageType::kSync) {  // a control cycle starts: close the last one
      if (syncs > 0) cycle_max = std::max(cycle_max, cycle_busy);
      cycle_busy = 0.0;
      ++syncs;
    }
    PerType& p = per[static_cast<int>(type)];
    ++p.frames;
    p.seconds += s;
    cycle_busy += s;
    if (syncs > 0) cycle_total += s;
    total += s;
    window_busy += s;
    ++frames;
  });
  if (!w.ok) {
    std::fprintf(stderr, "mrm-trace busload: %s:%d: %s\n", a.file.c_str(), w.error.line,
                 w.error.message.c_str());
    return 2;
  }
  const double span = (t_last - t0) / 1e9;
  std::printf("%llu frames over %.3f s, %.0f / %.0f bit/s, worst-case stuffing\n",
              static_cast<unsigned long long>(frames), span, r.nominal_bps, r.fd_data_bps);
  std::printf("  %-10s %9s %12s %8s\n", "frame", "count", "bus time s", "load");
  for (int k = 0; k < 8; ++k) {
    if (!per[k].frames) continue;
    std::printf("  %-10s %9llu %12.6f %7.2f%%\n", to_string(static_cast<MessageType>(k)),
                static_cast<unsigned long long>(per[k].frames), per[k].seconds,
                span > 0 ? 100.0 * per[k].seconds / span : 0.0);
  }
  if (span > 0) {
    std::printf("  average load %.2f%%, peak %.2f%% over %.0f ms windows (limit %.0f%%)\n",
                100.0 * total / span, 100.0 * std::max(peak, 0.0), a.window_s * 1e3,
                100.0 * a.limit);
  }
  if (syncs >= 2) {
    // The last cycle may be cut short by the end of the recording: left out.
    const double per_cycle = (cycle_total - cycle_busy) / static_cast<double>(syncs - 1);
    std::printf(
        "  per control cycle (SYNC to SYNC, %llu cycles): %.1f us of bus time on average, %.1f "
        "us at most: load %.2f%% on average, %.2f%% at most at %.0f Hz\n",
        static_cast<unsigned long long>(syncs - 1), per_cycle * 1e6, cycle_max * 1e6,
        100.0 * per_cycle * a.rate_hz, 100.0 * cycle_max * a.rate_hz, a.rate_hz);
  }
  // A trace's time base is the recorder's clock: on vcan (no bit timing) the
  // frames arrive as fast as the processes send them, so this is the load the
  // same traffic would put on a real bus at these bit rates.
  return span > 0 && total / span > a.limit ? 1 : 0;
}

}  // namespace mrm::trace
