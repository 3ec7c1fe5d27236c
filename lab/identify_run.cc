// SPDX-License-Identifier: Apache-2.0
#include "lab/identify_run.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "candump/candump.h"
#include "firmware/module/excitation.h"
#include "firmware/module/joint_module.h"
#include "sim_bus/direct_port.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"

namespace mrm::lab {

namespace {

// Every frame on the way to the simulated amplifier is also logged.
class Recorder {
 public:
  Recorder(sim::SimEndpoint* e, FILE* f, double h) : e_(e), f_(f), h_(h) {}
  void set_cycle(uint64_t k) { k_ = k; }
  void log(const CanFrame& fr) {
    const double t = static_cast<double>(k_) * h_;
    const auto sec = static_cast<long long>(t);
    const auto us = static_cast<long>(std::llround((t - static_cast<double>(sec)) * 1e6));
    std::fprintf(f_, "(%010lld.%06ld) vcan0 %s\n", sec, us, candump::format_frame(fr).c_str());
  }
  void hrt_on_frame(const CanFrame& fr) noexcept {
    log(fr);
    e_->hrt_on_frame(fr);
  }

 private:
  sim::SimEndpoint* e_;
  FILE* f_;
  double h_;
  uint64_t k_ = 0;
};

// A situation without contacts whose trajectories all start at rest at 0.
sim::Situation still_situation(const sim::BenchConfig& bench) {
  sim::Situation s;
  s.name = "identification";
  s.condition = bench.control.begin()->first;
  int most = 1;
  for (const auto& j : bench.joints) most = std::max(most, j.trajectory_of_joint);
  s.trajectories.assign(static_cast<size_t>(most), {});
  return s;
}

constexpr double kEntryDelayS = 0.01;  // pre-operational, sampling, before the NMT

}  // namespace

double identification_duration(const sim::BenchConfig& bench,
                               const module::IdentificationParams& limits) {
  return master::identification_duration(bench.plant.n, limits);
}

std::string check_identification_limits(const sim::BenchConfig& bench,
                                        const module::IdentificationParams& l) {
  return master::check_identification_limits(bench.control.begin()->second, l);
}

IdentifyRunResult run_identification(const IdentifyRunSpec& spec) {
  IdentifyRunResult res;
  const sim::BenchConfig& bench = *spec.bench;
  const int n = bench.plant.n;
  const sim::Situation sit = still_situation(bench);
  FILE* f = std::fopen((spec.trace_path + ".tmp").c_str(), "w");
  if (!f) {
    res.ok = false;
    res.error = spec.trace_path + ".tmp: cannot create";
    return res;
  }
  sim::SimulatedModules plant(bench, sit, spec.seed);
  sim::SimEndpoint endpoint(n, bench.amplifier_watchdog_cycles, bench.bus.format);
  Recorder rec(&endpoint, f, bench.period_s);
  sim::DirectPort<Recorder> port(&rec);
  std::vector<std::unique_ptr<module::JointModule>> joints;
  for (int i = 0; i < n; ++i) {
    module::JointModuleConfig c =
        sim::joint_module_config(bench, sit, i, control::ControllerKind::kAdrc);
    c.identification = spec.limits;
    c.identification_turn = static_cast<uint8_t>(i);
    c.identification_turns = static_cast<uint8_t>(n);
    joints.push_back(std::make_unique<module::JointModule>(c, &port));
    joints[i]->boot();
  }
  const double h = bench.period_s;
  res.duration_s = kEntryDelayS + identification_duration(bench, spec.limits) + 0.5;
  const uint64_t cycles = static_cast<uint64_t>(std::llround(res.duration_s / h));
  const uint64_t entry = static_cast<uint64_t>(std::llround(kEntryDelayS / h));
  res.joints.assign(static_cast<size_t>(n), {});
  std::vector<double> q0(static_cast<size_t>(n), 0.0);
  double tau[sim::kMaxJoints] = {}, x3[sim::kMaxJoints] = {};
  for (uint64_t k = 0; k < cycles; ++k) {
    rec.set_cycle(k);
    const uint32_t cycle = static_cast<uint32_t>(k);
    const CanFrame sync = endpoint.hrt_sync_frame(cycle);
    rec.log(sync);
    for (auto& j : joints) j->hrt_handle_frame(sync);
    for (int i = 0; i < n; ++i) {
      const sim::SensorReading& s = plant.reading(i);
      CanFrame fr;
      if (endpoint.hrt_sensor_frame(i, cycle, s.encoder_rad, s.tau_sensor_nm, &fr)) {
        rec.log(fr);
        joints[i]->hrt_handle_frame(fr);
      }
      if (joints[i]->cycle_pending()) joints[i]->hrt_run_cycle();
    }
    if (k == entry) {  // the master's command, after the joints have sampled
      CanFrame nmt;
      encode_nmt(NmtMsg{NmtCommand::kEnterIdentification, 0}, &nmt, bench.bus.format);
      rec.log(nmt);
      for (int i = 0; i < n; ++i) {
        joints[i]->hrt_handle_frame(nmt);
        res.joints[i].entered = joints[i]->drive_state() == DriveState::kIdentification;
        q0[i] = joints[i]->last_sample().q_rad;
      }
    }
    endpoint.hrt_close_cycle(tau);
    int identifying = 0;
    for (int i = 0; i < n; ++i) {
      JointOutcome& o = res.joints[i];
      if (joints[i]->drive_state() == DriveState::kIdentification) ++identifying;
      if (o.fault == FaultCode::kNone && joints[i]->fault() != FaultCode::kNone) {
        o.fault = joints[i]->fault();
        o.fault_t = static_cast<double>(k) * h;
      }
      if (k > entry && o.entered) {
        const double dq = joints[i]->last_sample().q_rad - q0[i];
        o.q_min = std::fmin(o.q_min, dq);
        o.q_max = std::fmax(o.q_max, dq);
        o.tau_max = std::fmax(o.tau_max, std::fabs(tau[i]));
      }
    }
    plant.hrt_apply(tau, x3, nullptr);
    if (spec.progress && k % 1000 == 0)
      spec.progress(static_cast<double>(k) * h, res.duration_s, identifying);
  }
  const bool good = std::fclose(f) == 0;
  if (!good || std::rename((spec.trace_path + ".tmp").c_str(), spec.trace_path.c_str()) != 0) {
    std::remove((spec.trace_path + ".tmp").c_str());
    res.ok = false;
    res.error = spec.trace_path + ": cannot write";
  }
  return res;
}

}  // namespace mrm::lab
