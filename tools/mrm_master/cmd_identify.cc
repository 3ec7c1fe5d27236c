// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_master/cmd_identify.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <vector>

#include "arm_config/arm_loader.h"
#include "candump/candump.h"
#include "cli/args.h"
#include "cli/ranges.h"
#include "cli/table_options.h"
#include "firmware/protocol/codec.h"
#include "hal/stop_signals.h"
#include "master/identification_run.h"
#include "tools/mrm_master/open_port.h"

namespace mrm::master {

namespace {

constexpr const char* kProg = "mrm-master identify";
constexpr uint64_t kEntryCycle = 10;  // lab/identify_run.cc: 0.01 s at 1 kHz

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The bus, recorded on the SYNC clock; what each joint said of itself.
class Session {
 public:
  Session(SocketCanPort* port, FILE* log, int joints, double h, wire::BusFormat fmt)
      : port_(port), log_(log), h_(h), fmt_(fmt), seen_(static_cast<size_t>(joints)) {}

  bool send(const CanFrame& f) {
    record(f);
    return port_->hrt_send(f) == CanTxResult::kOk;
  }
  void set_cycle(uint64_t k) { k_ = k; }
  // Reads frames until `done` or the deadline; false at the deadline.
  template <typename Done>
  bool read_until(Done done, int64_t deadline_ns) {
    while (!done()) {
      const int64_t left = deadline_ns - now_ns();
      if (left <= 0 || stop_flag().load()) return false;
      RxFrame rx;
      if (port_->hrt_receive(&rx, left) != CanRxResult::kFrame) continue;
      record(rx.frame);
      observe(rx.frame);
    }
    return true;
  }
  struct Joint {
    bool booted = false, identifying = false, entered = false;
    uint8_t last_command_cycle = 0;
    bool command_seen = false;
    FaultCode fault = FaultCode::kNone;
    uint64_t fault_cycle = 0;
    bool have_q0 = false;
    double q = 0.0, q0 = 0.0;
    JointOutcome outcome;
  };
  std::vector<Joint>& joints() { return seen_; }
  bool commands_in(uint32_t cycle) const {
    for (const Joint& j : seen_) {
      if (!j.command_seen || j.last_command_cycle != cycle_byte(cycle)) return false;
    }
    return true;
  }
  void mark_entry() {
    for (Joint& j : seen_) j.q0 = j.q, j.have_q0 = true;
  }

 private:
  void record(const CanFrame& f) {
    const double t = static_cast<double>(k_) * h_;
    const auto sec = static_cast<long long>(t);
    const auto us = static_cast<long>(std::llround((t - static_cast<double>(sec)) * 1e6));
    std::fprintf(log_, "(%010lld.%06ld) vcan0 %s\n", sec, us, candump::format_frame(f).c_str());
  }
  void observe(const CanFrame& f) {
    const FrameKind kind = classify(f.id);
    if (!is_valid_node(kind.node) || kind.node > seen_.size()) return;
    Joint& j = seen_[kind.node - 1];
    const uint8_t node = kind.node;
    if (kind.type == MessageType::kHeartbeat) {
      HeartbeatMsg m;
      if (decode_heartbeat(f, node, &m, fmt_) == DecodeResult::kOk) j.booted = true;
    } else if (kind.type == MessageType::kCommand) {
      CommandMsg m;
      if (decode_command(f, node, &m, fmt_) != DecodeResult::kOk) return;
      j.command_seen = true;
      j.last_command_cycle = m.cycle;
      if (j.entered) j.outcome.tau_max = std::fmax(j.outcome.tau_max, std::fabs(m.motor_torque_nm));
    } else if (kind.type == MessageType::kSensor) {
      SensorMsg m;
      if (decode_sensor(f, node, &m, fmt_) != DecodeResult::kOk) return;
      j.q = m.position_rad;
      if (j.entered && j.have_q0) {
        j.outcome.q_min = std::fmin(j.outcome.q_min, j.q - j.q0);
        j.outcome.q_max = std::fmax(j.outcome.q_max, j.q - j.q0);
      }
    } else if (kind.type == MessageType::kStatus) {
      StatusMsg m;
      if (decode_status(f, node, &m, fmt_) != DecodeResult::kOk) return;
      if (m.page != StatusPage::kDrive) return;
      j.identifying = m.drive.state == DriveState::kIdentification;
      j.entered = j.entered || j.identifying;
      note_fault(&j, m.drive.fault);
    } else if (kind.type == MessageType::kEmcy) {
      EmcyMsg m;
      if (decode_emcy(f, node, &m, fmt_) == DecodeResult::kOk) note_fault(&j, m.fault);
    }
  }
  void note_fault(Joint* j, FaultCode fault) const {
    if (fault == FaultCode::kNone || j->outcome.fault != FaultCode::kNone) return;
    j->outcome.fault = fault;
    j->outcome.fault_t = static_cast<double>(k_) * h_;
  }

  SocketCanPort* port_;
  FILE* log_;
  double h_;
  wire::BusFormat fmt_;
  uint64_t k_ = 0;
  std::vector<Joint> seen_;
};

}  // namespace

CLI::App* add_identify_command(CLI::App* app, IdentifyArgs* a) {
  CLI::App* c = app->add_subcommand(
      "identify",
      "The identification run on the bus: every joint (mrm-joint started with the same "
      "--identify-* limits) enters its identification mode; the bus is clocked in lock-step "
      "and recorded in candump format for `mrm-trace identify`.");
  c->add_option("--can", a->iface, "CAN interface (default: the bench's first bus, else can0)");
  c->add_option("--config", a->config, "bench file (its joints are the nodes 1..N)")
      ->required()
      ->check(cli::input_file(false));
  c->add_option("--out", a->out, "the trace to write (candump)")
      ->capture_default_str()
      ->check(cli::output_file());
  size_t rows = 0;
  const auto* table = module::identification_param_table(&rows);
  cli::add_table_options(c, table, rows, &a->limits, "identify-", module::kIdentificationFlags);
  cli::add_number(c, "--boot-timeout", &a->boot_timeout, cli::kWaitSeconds,
                  "seconds to wait for every joint's heartbeat")
      ->capture_default_str();
  c->add_flag("--quiet", a->quiet, "no progress display");
  return c;
}

int cmd_identify(const IdentifyArgs& a) {
  install_stop_handlers();  // Ctrl-C ends the wait and the run, the trace removed
  arm::ArmConfig bench;
  std::string error;
  if (!config::load_arm(a.config, &bench, &error)) {
    std::fprintf(stderr, "%s: %s\n", kProg, error.c_str());
    return 2;
  }
  const std::string bad = check_identification_limits(bench.control.begin()->second, a.limits);
  if (!bad.empty()) {
    std::fprintf(stderr, "%s: %s\n", kProg, bad.c_str());
    return 2;
  }
  const int n = bench.n();
  const double h = bench.period_s;
  std::string iface = a.iface;
  if (iface.empty()) iface = bench.bus.buses.empty() ? "can0" : bench.bus.buses.front().interface;
  auto port = open_port(iface, bench.bus.format == wire::BusFormat::kFd);
  if (!port) return 3;
  FILE* log = std::fopen((a.out + ".tmp").c_str(), "w");
  if (!log) {
    std::fprintf(stderr, "%s: --out %s.tmp: cannot create\n", kProg, a.out.c_str());
    return 2;
  }
  Session bus(port.get(), log, n, h, bench.bus.format);
  auto fail = [&](int status, const std::string& why) {
    std::fclose(log);
    std::remove((a.out + ".tmp").c_str());
    std::fprintf(stderr, "%s: %s\n", kProg, why.c_str());
    return status;
  };
  // 1. Every joint's boot-up or heartbeat (pre-operational: no torque yet).
  const bool booted = bus.read_until(
      [&] {
        for (const auto& j : bus.joints()) {
          if (!j.booted) return false;
        }
        return true;
      },
      now_ns() + static_cast<int64_t>(a.boot_timeout * 1e9));
  if (!booted) {
    for (size_t i = 0; i < bus.joints().size(); ++i) {
      if (!bus.joints()[i].booted)
        return fail(4, "joint " + std::to_string(i + 1) + " on " + iface +
                           ": no heartbeat within --boot-timeout " +
                           std::to_string(a.boot_timeout) + " s");
    }
    return fail(128 + SIGINT, "stopped");
  }
  // 2. The run, clocked in lock-step.
  IdentifyRunResult res;
  res.duration_s =
      static_cast<double>(kEntryCycle) * h + identification_duration(n, a.limits) + 0.5;
  const uint64_t cycles = static_cast<uint64_t>(std::llround(res.duration_s / h));
  const CanFrame nmt_frame = [&] {
    CanFrame f;
    encode_nmt(NmtMsg{NmtCommand::kEnterIdentification, 0}, &f, bench.bus.format);
    return f;
  }();
  for (uint64_t k = 0; k < cycles; ++k) {
    bus.set_cycle(k);
    CanFrame sync;
    encode_sync(SyncMsg{static_cast<uint32_t>(k)}, &sync, bench.bus.format);
    if (!bus.send(sync)) return fail(3, iface + " refused the SYNC frame");
    const uint32_t cycle = static_cast<uint32_t>(k);
    if (!bus.read_until([&] { return bus.commands_in(cycle); },
                        now_ns() + static_cast<int64_t>(a.lockstep_timeout * 1e9))) {
      if (stop_flag().load()) return fail(128 + SIGINT, "stopped");
      for (size_t i = 0; i < bus.joints().size(); ++i) {
        const auto& j = bus.joints()[i];
        if (!j.command_seen || j.last_command_cycle != cycle_byte(cycle))
          return fail(4, "joint " + std::to_string(i + 1) + ": no COMMAND for SYNC " +
                             std::to_string(k) + " within " + std::to_string(a.lockstep_timeout) +
                             " s: the run cannot go on in lock-step");
      }
    }
    if (k == kEntryCycle) {  // after the joints have sampled, as in-process
      if (!bus.send(nmt_frame)) return fail(3, iface + " refused the NMT frame");
      bus.mark_entry();
    }
    if (!a.quiet && k % 1000 == 0) {
      int identifying = 0;
      for (const auto& j : bus.joints()) identifying += j.identifying;
      std::fprintf(stderr, "\ridentify: %6.1f / %.1f s, %d joint(s) identifying",
                   static_cast<double>(k) * h, res.duration_s, identifying);
    }
  }
  if (!a.quiet) std::fputc('\n', stderr);
  // 3. Every joint back to pre-operational; the trace closed.
  CanFrame preop;
  encode_nmt(NmtMsg{NmtCommand::kEnterPreOperational, 0}, &preop, bench.bus.format);
  bus.send(preop);
  const bool good = std::fclose(log) == 0;
  if (!good || std::rename((a.out + ".tmp").c_str(), a.out.c_str()) != 0) {
    std::remove((a.out + ".tmp").c_str());
    std::fprintf(stderr, "%s: --out %s: cannot write\n", kProg, a.out.c_str());
    return 2;
  }
  for (auto& j : bus.joints()) {
    j.outcome.entered = j.entered;
    res.joints.push_back(j.outcome);
  }
  return print_identification_outcome(res, a.limits, a.out, kProg);
}

}  // namespace mrm::master
