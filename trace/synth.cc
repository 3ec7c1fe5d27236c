// SPDX-License-Identifier: Apache-2.0
#include "trace/synth.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "candump/candump.h"
#include "firmware/module/joint_module.h"
#include "firmware/ports/send_only_port.h"
#include "sim_bus/lockstep_runner.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"

namespace mrm::trace {

namespace {

// The "bus": logs each frame, then delivers it to the amplifier endpoint.
class LoggingPort final : public SendOnlyCanPort {
 public:
  LoggingPort(FILE* f, sim::SimEndpoint* ep, const SynthSpec& s) : f_(f), ep_(ep) {
    e_.iface = s.iface;
    epoch_us_ = s.epoch_s * 1'000'000;
  }
  // Moves the clock to t_us (never back); returns the new time.
  int64_t cycle_start(int64_t t_us) {
    now_us_ = std::max(now_us_ + 10, t_us);
    return now_us_;
  }
  int64_t now() const { return now_us_; }
  void log(const CanFrame& fr) {
    const int64_t t = epoch_us_ + now_us_;
    e_.sec = t / 1'000'000;
    e_.frac = static_cast<uint32_t>(t % 1'000'000);
    e_.frame = fr;
    std::fputs(candump::format_line(e_).c_str(), f_);
    std::fputc('\n', f_);
    now_us_ += 10;
  }
  CanTxResult hrt_send(const CanFrame& fr) noexcept override {
    log(fr);
    ep_->hrt_on_frame(fr);
    return CanTxResult::kOk;
  }

 private:
  FILE* f_;
  sim::SimEndpoint* ep_;
  candump::Entry e_;
  int64_t epoch_us_ = 0, now_us_ = -10;
};

}  // namespace

bool synth_trace(const SynthSpec& spec, const std::string& path, std::string* error) {
  const sim::BenchConfig& bench = *spec.bench;
  const sim::Situation& sit = *spec.situation;
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) {
    *error = "cannot create " + tmp + ": " + std::strerror(errno);
    return false;
  }
  sim::SimulatedModules plant(bench, sit, spec.seed ? spec.seed : sit.seed);
  const int n = plant.joints();
  sim::SimEndpoint endpoint(n, bench.amplifier_watchdog_cycles, bench.bus.format);
  for (int i = 0; i < n; ++i) endpoint.set_torque_limit(i, plant.torque_limit_nm(i));
  LoggingPort port(f, &endpoint, spec);
  std::vector<std::unique_ptr<module::JointModule>> joints;
  for (int i = 0; i < n; ++i) {
    joints.push_back(std::make_unique<module::JointModule>(
        sim::joint_module_config(bench, sit, i, spec.controller), &port));
    joints[i]->boot();
  }
  const uint64_t cycles = static_cast<uint64_t>(std::llround(spec.duration_s / plant.period_s()));
  const int64_t period_us = std::llround(plant.period_s() * 1e6);
  double tau[sim::kMaxJoints] = {}, x3[sim::kMaxJoints] = {};
  sim::CycleRecord rec;
  const int64_t deadline_us = std::llround(bench.safety.sensor_deadline_s * 1e6);
  int64_t now_us = 0;
  for (uint64_t k = 0; k < cycles; ++k) {
    const uint32_t cycle = static_cast<uint32_t>(k);
    now_us = port.cycle_start(static_cast<int64_t>(k) * period_us);
    const CanFrame sync = endpoint.hrt_sync_frame(cycle);
    port.log(sync);
    for (auto& j : joints) j->hrt_handle_frame(sync);
    if (std::find(spec.late_sensor_cycles.begin(), spec.late_sensor_cycles.end(), cycle) !=
        spec.late_sensor_cycles.end()) {
      // The sensor deadline passes before the samples come: held data.
      now_us = port.cycle_start(now_us + deadline_us);
      for (auto& j : joints) {
        if (j->cycle_pending()) j->hrt_run_cycle();
      }
    }
    for (int i = 0; i < n; ++i) {
      const sim::SensorReading& s = plant.reading(i);
      CanFrame fr;
      if (endpoint.hrt_sensor_frame(i, cycle, s.encoder_rad, s.tau_sensor_nm, &fr)) {
        port.log(fr);
        // Every joint sees every frame on a bus; each takes its own.
        for (auto& j : joints) j->hrt_handle_frame(fr);
      }
      if (joints[i]->cycle_pending()) joints[i]->hrt_run_cycle();
    }
    if (k == 0) {  // the bench master's NMT start, as sim_bus/lockstep_runner.cc
      CanFrame start;
      encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &start, bench.bus.format);
      port.log(start);
      for (auto& j : joints) j->hrt_handle_frame(start);
    }
    endpoint.hrt_close_cycle(tau);
    for (int i = 0; i < n; ++i) x3[i] = joints[i]->last_output().x3;
    plant.hrt_apply(tau, x3, &rec);
  }
  if (spec.end == SynthEnd::kSyncTimeout) {
    port.cycle_start(port.now() + std::llround(bench.safety.sync_timeout_s * 1e6));
    for (auto& j : joints) j->hrt_on_sync_timeout();
  }
  if (spec.end != SynthEnd::kNone) {
    port.cycle_start(port.now() + 500'000);
    for (auto& j : joints) j->disable_amplifier();
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = "cannot write " + path + ": " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace mrm::trace
