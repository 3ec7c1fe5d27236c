// SPDX-License-Identifier: Apache-2.0
// mrm-can-latency (run it as tools/can-latency): what a real mrm-joint process
// adds to the bus's own round trip, measured in one run on one interface.
//   (i)  floor: a bare two-process raw-socket ping-pong (8-byte frames, a
//        blocking write then a blocking read);
//   (ii) a real mrm-joint: this process plays the simulator (SYNC, then a
//        SENSOR frame with valid E2E from the firmware codec) and waits for
//        the COMMAND answering it.
// Both are timed the same two ways: CLOCK_MONOTONIC around write + read
// (what a caller sees: the timed path is one write and one blocking read) and
// the kernel's receive timestamps of the outgoing and the answering frame on a
// second, passive socket (SO_TIMESTAMPNS; what the bus sees).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/parse.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "tools/mrm_can_latency/raw_can.h"

namespace {

using mrm::CanFrame;
using mrm::latency::now_ns;
using mrm::latency::RawCan;

constexpr uint32_t kPingId = 0x7A1, kPongId = 0x7A2;  // unused by the protocol

struct Options {
  int exchanges = 5000;
  int warmup = 200;
  int gap_us = 300;
  std::string iface = "vcan0";
  std::string joint_bin;
  std::string config;
  bool verbose = false;
};

struct Samples {
  std::vector<double> user_us, kernel_us;
};

struct Summary {
  double p50 = 0, p99 = 0, max = 0, mean = 0;
};

Summary summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))]; };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

// The command line (cli/): a mistake exits 2 naming the flag, the value and
// the reason; kGoOn when the run goes ahead.
int parse_args(int argc, char** argv, Options* o) {
  CLI::App app{
      "Measures, in one run on one CAN interface (default vcan0; tools/can-latency runs "
      "through tools/with-vcan, i.e. inside User-mode Linux on a kernel without CAN): "
      "(i) the floor: a two-process raw-socket ping-pong, 8-byte frames, blocking write then "
      "read: round trip p50 / p99 / max; (ii) SENSOR in to COMMAND out of a real mrm-joint "
      "process (this process sends SYNC, waits --gap-us so the joint is idle again, then sends "
      "SENSOR with valid E2E and waits for the COMMAND): p50 / p99 / max; and the ratio "
      "(ii)/(i) at p50 (target <= 1.5). Each is timed with CLOCK_MONOTONIC around write+read "
      "and with the kernel receive timestamps (SO_TIMESTAMPNS) of both frames on a second, "
      "passive socket."};
  using mrm::cli::add_number;
  // Every exchange's two samples are kept (16 bytes each): 1e7 is 160 MB.
  add_number(&app, "--exchanges", &o->exchanges, {1, 1e7, "exchanges"},
             "measured exchanges per part")
      ->capture_default_str();
  add_number(&app, "--warmup", &o->warmup, {0, 1e6, "exchanges"},
             "exchanges before measuring, discarded")
      ->capture_default_str();
  add_number(&app, "--gap-us", &o->gap_us, {0, 1e6, "us"}, "SYNC to SENSOR gap in part (ii)")
      ->capture_default_str();
  app.add_option("--iface", o->iface, "CAN interface")->capture_default_str();
  app.add_option("--joint-bin", o->joint_bin, "mrm-joint to start (default: next to this binary)")
      ->check(mrm::cli::input_file(false));
  app.add_option("--config", o->config, "bench file passed to mrm-joint (default: its own)")
      ->check(mrm::cli::input_file(false));
  app.add_flag("--verbose", o->verbose, "show mrm-joint's output");
  app.footer("Exit status: 0 done, 1 the measurement failed, 2 bad input.");
  return mrm::cli::parse(app, argc, argv);
}

// The kernel side of an exchange, read after it is timed: a second socket of
// this process (loopback delivers every frame to every other socket) got the
// outgoing and the answering frame with their SO_TIMESTAMPNS receive times.
// Reading it outside the timed window keeps the timed path one write and one
// read, exactly the bare ping-pong.
void tap_stamps(RawCan* tap, uint32_t out_id, uint32_t in_id, int64_t* k_out, int64_t* k_in) {
  CanFrame f;
  int64_t ts;
  while (!*k_in && tap->read(&f, &ts)) {
    if (f.id == out_id) *k_out = ts;
    if (f.id == in_id && *k_out) *k_in = ts;
  }
}

void drain(RawCan* tap) {
  CanFrame f;
  int64_t ts;
  while (tap->read(&f, &ts, false)) {
  }
}

// The echo side of the ping-pong: answers every ping with a pong of the same data.
[[noreturn]] void echo_child(const std::string& iface) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  RawCan can;
  std::string error;
  if (!can.open(iface, {kPingId}, false, &error)) {
    std::fprintf(stderr, "can-latency echo: %s\n", error.c_str());
    _exit(3);
  }
  CanFrame f;
  int64_t ts;
  while (can.read(&f, &ts)) {
    f.id = kPongId;
    if (!can.write(f)) _exit(4);
  }
  _exit(0);
}

bool ping_pong(const Options& o, Samples* s, std::string* error) {
  const pid_t child = fork();
  if (child == 0) echo_child(o.iface);
  RawCan can, tap;
  bool ok = can.open(o.iface, {kPongId}, false, error) &&
            tap.open(o.iface, {kPingId, kPongId}, false, error);
  CanFrame ping;
  ping.id = kPingId;
  ping.len = 8;
  // Until the echo process has bound its socket, pings go unanswered.
  bool ready = false;
  for (int i = 0; ok && !ready && i < 200; ++i) {
    ping.data[0] = 0xEE;
    can.write(ping);
    CanFrame f;
    int64_t ts;
    usleep(20000);
    while (can.read(&f, &ts, false)) {
      if (f.id == kPongId) ready = true;
    }
  }
  drain(&tap);
  if (ok && !ready) {
    *error = "the ping-pong echo process never answered";
    ok = false;
  }
  for (int i = 0; ok && i < o.warmup + o.exchanges; ++i) {
    for (int b = 0; b < 8; ++b) ping.data[b] = static_cast<uint8_t>(i >> (8 * (b % 4)));
    ping.data[7] = 0x5A;
    const int64_t t0 = now_ns();
    if (!can.write(ping)) {
      *error = "write(ping) failed";
      ok = false;
      break;
    }
    CanFrame f;
    for (;;) {
      int64_t ts;
      if (!can.read(&f, &ts)) {
        *error = "no pong within 3 s (exchange " + std::to_string(i) + ")";
        ok = false;
        break;
      }
      if (std::memcmp(f.data, ping.data, 8) == 0) break;
    }
    const int64_t t1 = now_ns();
    int64_t k0 = 0, k1 = 0;
    tap_stamps(&tap, kPingId, kPongId, &k0, &k1);
    if (ok && i >= o.warmup) {
      s->user_us.push_back((t1 - t0) / 1e3);
      if (k0 && k1) s->kernel_us.push_back((k1 - k0) / 1e3);
    }
  }
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
  return ok;
}

pid_t start_joint(const Options& o) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (!o.verbose) {
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null) {
      dup2(fileno(null), STDOUT_FILENO);
      dup2(fileno(null), STDERR_FILENO);
    }
  }
  std::vector<std::string> args = {o.joint_bin,  "--joint",      "1",
                                   "--can",      o.iface,        "--situation",
                                   "delighting", "--controller", "adrc"};
  if (!o.config.empty()) {
    args.push_back("--config");
    args.push_back(o.config);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  std::fprintf(stderr, "can-latency: cannot run %s: %s\n", argv[0], std::strerror(errno));
  _exit(127);
}

bool joint_exchange(const Options& o, Samples* s, std::string* error) {
  RawCan can, tap;
  const uint32_t sensor = mrm::sensor_id(1), command = mrm::command_id(1);
  if (!can.open(o.iface, {command, mrm::heartbeat_id(1)}, false, error) ||
      !tap.open(o.iface, {sensor, command}, false, error)) {
    return false;
  }
  const pid_t joint = start_joint(o);
  bool ok = false;
  CanFrame f;
  int64_t ts;
  // The joint announces itself with heartbeats until the first SYNC.
  for (int64_t until = now_ns() + 10'000'000'000; now_ns() < until;) {
    if (can.read(&f, &ts) && f.id == mrm::heartbeat_id(1)) {
      ok = true;
      break;
    }
  }
  if (!ok) *error = "mrm-joint (" + o.joint_bin + ") sent no heartbeat within 10 s";
  mrm::AliveCounter alive;
  for (int k = 0; ok && k < o.warmup + o.exchanges; ++k) {
    const uint32_t cycle = static_cast<uint32_t>(k);
    CanFrame sync, nmt, sens;
    mrm::encode_sync(mrm::SyncMsg{cycle}, &sync);
    mrm::SensorMsg m;
    m.cycle = mrm::cycle_byte(cycle);
    m.alive = alive.next();
    mrm::encode_sensor(1, m, &sens);
    can.write(sync);
    // Let the joint take the SYNC and block again, so what follows is one
    // frame in and one frame out, like the ping-pong.
    if (o.gap_us) usleep(static_cast<useconds_t>(o.gap_us));
    const int64_t t0 = now_ns();
    can.write(sens);
    for (;;) {
      if (!can.read(&f, &ts)) {
        *error = "mrm-joint sent no COMMAND for cycle " + std::to_string(k) + " within 3 s";
        ok = false;
        break;
      }
      if (f.id == command && f.len >= 3 && f.data[2] == mrm::cycle_byte(cycle)) break;
    }
    const int64_t t1 = now_ns();
    int64_t k0 = 0, k1 = 0;
    if (ok) tap_stamps(&tap, sensor, command, &k0, &k1);
    if (ok && k >= o.warmup) {
      s->user_us.push_back((t1 - t0) / 1e3);
      if (k0 && k1) s->kernel_us.push_back((k1 - k0) / 1e3);
    }
    if (k == 0) {  // operational from cycle 1 on: the control law runs, as on the bench
      mrm::encode_nmt(mrm::NmtMsg{mrm::NmtCommand::kStart, 1}, &nmt);
      can.write(nmt);
    }
  }
  kill(joint, SIGTERM);
  waitpid(joint, nullptr, 0);
  return ok;
}

void row(const char* label, const Summary& s) {
  std::printf("  %-38s %9.1f %9.1f %9.1f %9.1f\n", label, s.p50, s.p99, s.max, s.mean);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int rc = parse_args(argc, argv, &o); rc != mrm::cli::kGoOn) return rc;
  if (o.joint_bin.empty()) {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    o.joint_bin = (ec ? std::filesystem::path(".") : self.parent_path()) / "mrm-joint";
  }
  signal(SIGPIPE, SIG_IGN);
  Samples floor, joint;
  std::string error;
  if (!ping_pong(o, &floor, &error)) {
    std::fprintf(stderr, "can-latency: ping-pong: %s\n", error.c_str());
    return 1;
  }
  if (!joint_exchange(o, &joint, &error)) {
    std::fprintf(stderr, "can-latency: mrm-joint: %s\n", error.c_str());
    return 1;
  }
  utsname u{};
  uname(&u);
  const Summary fu = summarize(floor.user_us), fk = summarize(floor.kernel_us);
  const Summary ju = summarize(joint.user_us), jk = summarize(joint.kernel_us);
  std::printf("can-latency on %s, kernel %s %s, %d exchanges per part (%d warm-up discarded)\n\n",
              o.iface.c_str(), u.release, u.machine, o.exchanges, o.warmup);
  std::printf("  %-38s %9s %9s %9s %9s\n", "round trip, microseconds", "p50", "p99", "max", "mean");
  row("(i)  ping-pong floor, clock_gettime", fu);
  row("     ping-pong floor, kernel rx stamps", fk);
  row("(ii) SENSOR->COMMAND mrm-joint, clock", ju);
  row("     SENSOR->COMMAND mrm-joint, kernel", jk);
  const double ratio_u = fu.p50 > 0 ? ju.p50 / fu.p50 : 0;
  const double ratio_k = fk.p50 > 0 ? jk.p50 / fk.p50 : 0;
  std::printf(
      "\n  ratio (ii)/(i) at p50: %.2f (clock_gettime), %.2f (kernel stamps); target <= 1.5: %s\n",
      ratio_u, ratio_k, ratio_u <= 1.5 ? "met" : "NOT met");
  return 0;
}
