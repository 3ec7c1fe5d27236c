// SPDX-License-Identifier: Apache-2.0
// Micro-benchmarks: one joint's control step (ADRC, both baselines), one
// joint-module cycle (SYNC and SENSOR decoded, the law, COMMAND encoded), one
// plant cycle of the shipped benches of 2, 3, 6 and 7 joints with RK4 and with
// ROS2, one plant step of a 6-joint arm (planar against the general axes
// path), and the chain dynamics for n = 2 and 6.
// Run: ./build/bench_control (not a ctest; docs/speed.md quotes its figures).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench_config/bench_loader.h"
#include "firmware/control/adrc_controller.h"
#include "firmware/control/baseline_controller.h"
#include "firmware/control/trajectory.h"
#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "sim_bus/chain_dynamics.h"
#include "sim_bus/lockstep_runner.h"
#include "sim_bus/plant.h"

namespace {

using mrm::control::AdrcController;
using mrm::control::BaselineController;
using mrm::control::ControlOutput;
using mrm::control::JointController;
using mrm::control::JointControlParams;
using mrm::control::JointMeasurement;
using mrm::control::JointReference;

constexpr double kPi = 3.14159265358979323846;

mrm::control::SineTrajectory PaperTrajectory() {
  const mrm::control::SineTerm terms[2] = {{0.3, kPi / 20.0, 0.0}, {kPi / 18.0, kPi / 10.0, 0.0}};
  mrm::control::SineTrajectory t;
  t.set(terms, 2, 1.0);
  return t;
}

// Steps c along the paper's trajectory with a small tracking error; the
// reference is precomputed so only the step is timed.
void StepLoop(benchmark::State& state, JointController& c) {
  const mrm::control::SineTrajectory traj = PaperTrajectory();
  constexpr int kN = 4096;
  static JointReference refs[kN];
  static JointMeasurement meas[kN];
  for (int k = 0; k < kN; ++k) {
    const double t = k * 1e-3;
    refs[k] = traj.evaluate(t);
    meas[k] = {refs[k].q + 2e-4 * std::sin(7.0 * t), 0.3 * std::sin(2.0 * t)};
  }
  c.reset(meas[0], refs[0]);
  int k = 0;
  for (auto _ : state) {
    ControlOutput o = c.hrt_step(meas[k], refs[k]);
    benchmark::DoNotOptimize(o);
    k = (k + 1) & (kN - 1);
    if (k == 0) c.reset(meas[0], refs[0]);
  }
}

void BM_AdrcStep(benchmark::State& state) {
  AdrcController c{JointControlParams{}};
  StepLoop(state, c);
}
BENCHMARK(BM_AdrcStep);

void BM_BaselineSgnStep(benchmark::State& state) {
  BaselineController c{JointControlParams{}, false};
  StepLoop(state, c);
}
BENCHMARK(BM_BaselineSgnStep);

void BM_BaselineSatStep(benchmark::State& state) {
  BaselineController c{JointControlParams{}, true};
  StepLoop(state, c);
}
BENCHMARK(BM_BaselineSatStep);

void BM_TrajectoryEvaluate(benchmark::State& state) {
  const mrm::control::SineTrajectory traj = PaperTrajectory();
  double t = 0.0;
  for (auto _ : state) {
    JointReference r = traj.evaluate(t);
    benchmark::DoNotOptimize(r);
    t += 1e-3;
  }
}
BENCHMARK(BM_TrajectoryEvaluate);

// Advances the plant one control period (h = 1 ms) per iteration with no
// human contact, from (q0, qd0) again every simulated second.
void AdvanceLoop(benchmark::State& state, mrm::sim::Plant& plant, const mrm::sim::VecN& q0,
                 const mrm::sim::VecN& qd0, const mrm::sim::VecN& tau) {
  plant.reset(q0, qd0);
  auto no_contact = [](double, int) { return 0.0; };
  double t = 0.0;
  for (auto _ : state) {
    plant.advance(tau, 1e-3, t, no_contact);
    benchmark::DoNotOptimize(plant.state().q.data());
    t += 1e-3;
    if (t > 1.0) {  // keep the state in a bounded, typical region
      plant.reset(q0, qd0);
      t = 0.0;
    }
  }
  state.counters["substeps"] = plant.params().substeps_per_cycle;
}

// One control period (h = 1 ms, 10 RK4 substeps) of the default 2-joint plant.
void BM_PlantAdvance2Joint(benchmark::State& state) {
  mrm::sim::PlantParams pp;
  pp.n = 2;
  pp.substeps_per_cycle = 10;
  mrm::sim::Plant plant(pp);
  mrm::sim::VecN q0(2), qd0(2), tau(2);
  q0 << 0.1, -0.2;
  qd0 << 0.05, 0.0;
  tau << 0.01, -0.005;
  AdvanceLoop(state, plant, q0, qd0, tau);
}
BENCHMARK(BM_PlantAdvance2Joint);

// One control period (10 substeps) of a 6-joint rigid-sensor arm: arg 0 the
// planar fast path (parallel axes), 1 the general path on the same arm, 2 the
// general path on alternating axes (each joint turned 90 degrees).
void BM_PlantAdvance6Joint(benchmark::State& state) {
  const int layout = static_cast<int>(state.range(0));
  mrm::sim::PlantParams pp;
  pp.n = 6;
  pp.substeps_per_cycle = 10;
  for (int i = 1; i < 6 && layout == 2; ++i)
    pp.joints[i].axis = mrm::sim::JointAxis::kPerpendicular;
  mrm::sim::Plant plant(
      pp, layout == 0 ? mrm::sim::Plant::Dynamics::kAuto : mrm::sim::Plant::Dynamics::kGeneral);
  mrm::sim::VecN q0(6), qd0(6), tau(6);
  for (int i = 0; i < 6; ++i) {
    q0[i] = 0.1 * (i + 1);
    qd0[i] = 0.05 * (i % 2 ? -1.0 : 1.0);
    tau[i] = 0.01 * (i % 3) - 0.005;
  }
  AdvanceLoop(state, plant, q0, qd0, tau);
}
BENCHMARK(BM_PlantAdvance6Joint)->Arg(0)->Arg(1)->Arg(2);

mrm::sim::BenchConfig LoadBench(const char* relative) {
  mrm::sim::BenchConfig b;
  std::string error;
  if (!mrm::config::load_bench(std::string(MRM_SOURCE_DIR "/") + relative, &b, &error)) {
    std::fprintf(stderr, "bench_control: %s\n", error.c_str());
    std::exit(2);
  }
  return b;
}

// A CanPort that only counts what the module sends (the COMMAND, now and then STATUS).
class CountingPort final : public mrm::CanPort {
 public:
  mrm::CanTxResult hrt_send(const mrm::CanFrame& f) noexcept override {
    sent += f.len;
    return mrm::CanTxResult::kOk;
  }
  mrm::CanRxResult hrt_receive(mrm::RxFrame*, int64_t) noexcept override {
    return mrm::CanRxResult::kTimeout;
  }
  bool set_filters(const mrm::CanFilter*, size_t) noexcept override { return true; }
  mrm::CanBusState hrt_bus_state() const noexcept override {
    return mrm::CanBusState::kErrorActive;
  }
  mrm::CanCounters counters() const noexcept override { return {}; }
  uint64_t sent = 0;
};

// One cycle of joint 1 of the 2-joint bench, operational, ADRC: SYNC and SENSOR
// frames decoded (E2E checked), the law, COMMAND encoded and sent. The sensor frames
// follow the trajectory with a small error; they are encoded before timing.
void BM_JointModuleCycle(benchmark::State& state) {
  static const mrm::sim::BenchConfig bench = LoadBench("config/bench_2joint.yaml");
  const mrm::module::JointModuleConfig cfg = mrm::sim::joint_module_config(
      bench, bench.situations.at("delighting"), 0, mrm::control::ControllerKind::kAdrc);
  CountingPort port;
  mrm::module::JointModule m(cfg, &port);
  m.boot();
  // A multiple of 256 (the cycle byte) and of 16 (the alive counter); the samples are
  // periodic in it, so the sequence repeats without a jump.
  constexpr int kN = 4096;
  static mrm::CanFrame sensor[kN];
  mrm::AliveCounter alive;
  for (int k = 0; k < kN; ++k) {
    const double phase = 2.0 * kPi * k / kN;
    mrm::SensorMsg s;
    s.position_rad = 0.02 * std::sin(phase);
    s.joint_torque_nm = 0.1 * std::cos(phase);
    s.cycle = mrm::cycle_byte(static_cast<uint32_t>(k));
    s.alive = alive.next();
    mrm::encode_sensor(cfg.node, s, &sensor[k]);
  }
  mrm::CanFrame start;
  mrm::encode_nmt(mrm::NmtMsg{mrm::NmtCommand::kStart, 0}, &start);
  m.hrt_handle_frame(start);
  uint32_t cycle = 0;  // the SYNC counter never goes back (that would be a master restart)
  for (auto _ : state) {
    mrm::CanFrame sync;
    mrm::encode_sync(mrm::SyncMsg{cycle}, &sync);  // the master's part: a few byte stores
    m.hrt_handle_frame(sync);
    m.hrt_handle_frame(sensor[cycle & (kN - 1)]);
    if (m.cycle_ready()) m.hrt_run_cycle();
    ++cycle;
  }
  benchmark::DoNotOptimize(port.sent);
  state.counters["faults"] = static_cast<double>(m.counters().faults);
  state.counters["held"] = static_cast<double>(m.counters().held_cycles);
}
BENCHMARK(BM_JointModuleCycle);

// One control period of a shipped bench's plant (no human contact, the initial
// state of the bench's trajectory, from there again every simulated second):
// arg 0 the bench, arg 1 the integrator (0: RK4 at the substeps the bench ships with,
// or, for a bench that ships ROS2, at those it had with RK4: 5 on the 2-joint bench, 10 on
// the chain; 1: ROS2 at 2 steps, what the 2-joint bench ships with, the same on every
// bench so that the rows compare joint counts). The per-joint figure is the cost at n
// joints over n.
void BM_PlantCycle(benchmark::State& state) {
  static const char* const kBenches[] = {
      "config/bench_2joint.yaml", "config/family/j3_light_end.yaml", "config/chain_6joint.yaml",
      "config/family/j7_chain_fric_low.yaml"};
  mrm::sim::PlantParams pp = LoadBench(kBenches[state.range(0)]).plant;
  if (state.range(1) == 0) {
    if (pp.integrator == mrm::sim::PlantParams::Integrator::kRosenbrock2) {
      pp.substeps_per_cycle = pp.n == 2 ? 5 : 10;  // RK4 is not stable at ROS2's steps
    }
    pp.integrator = mrm::sim::PlantParams::Integrator::kRk4;
  } else {
    pp.integrator = mrm::sim::PlantParams::Integrator::kRosenbrock2;
    pp.substeps_per_cycle = 2;
  }
  mrm::sim::Plant plant(pp);
  mrm::sim::VecN q0(pp.n), qd0(pp.n), tau(pp.n);
  for (int i = 0; i < pp.n; ++i) {
    q0[i] = 0.1 * (i + 1);
    qd0[i] = 0.002 * (i % 2 ? -1.0 : 1.0);  // in and out of the stiction zone
    tau[i] = 0.02 * (i % 3) - 0.01;
  }
  AdvanceLoop(state, plant, q0, qd0, tau);
  state.counters["joints"] = pp.n;
  state.counters["ns_per_joint"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * pp.n,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PlantCycle)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->ArgNames({"bench", "ros2"});

void BM_ChainTerms(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  mrm::sim::PlantParams pp;
  pp.n = n;
  mrm::sim::VecN q(n), qd(n);
  for (int i = 0; i < n; ++i) {
    q[i] = 0.1 * (i + 1);
    qd[i] = -0.05 * i;
  }
  mrm::sim::ChainTerms terms;
  for (auto _ : state) {
    mrm::sim::chain_terms(pp, q, qd, &terms);
    benchmark::DoNotOptimize(terms.mass.data());
    benchmark::DoNotOptimize(terms.bias.data());
  }
}
BENCHMARK(BM_ChainTerms)->Arg(2)->Arg(6);

// The general path's terms (links and rigid rotors) on alternating axes.
void BM_ArmTerms(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  mrm::sim::PlantParams pp;
  pp.n = n;
  for (int i = 1; i < n; ++i) pp.joints[i].axis = mrm::sim::JointAxis::kPerpendicular;
  double q[mrm::sim::kMaxJoints], qd[mrm::sim::kMaxJoints];
  for (int i = 0; i < n; ++i) {
    q[i] = 0.1 * (i + 1);
    qd[i] = -0.05 * i;
  }
  mrm::sim::ArmTerms terms;
  for (auto _ : state) {
    mrm::sim::arm_terms(pp, q, qd, nullptr, mrm::sim::ArmRotors::kRigid, &terms);
    benchmark::DoNotOptimize(terms.mass);
    benchmark::DoNotOptimize(terms.bias);
  }
}
BENCHMARK(BM_ArmTerms)->Arg(2)->Arg(6);

}  // namespace
