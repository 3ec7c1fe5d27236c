// Micro-benchmarks: one joint's control step (ADRC, both baselines), one
// plant step of the 2-joint bench, and the chain dynamics for n = 2 and 6.
// Run: ./build/bench_control (not a ctest).
#include <benchmark/benchmark.h>

#include <cmath>

#include "firmware/control/adrc_controller.h"
#include "firmware/control/baseline_controller.h"
#include "firmware/control/trajectory.h"
#include "sim_bus/chain_dynamics.h"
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
    ControlOutput o = c.step(meas[k], refs[k]);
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

// One control period (h = 1 ms, 10 RK4 substeps) of the default 2-joint plant
// with no human contact.
void BM_PlantAdvance2Joint(benchmark::State& state) {
  mrm::sim::PlantParams pp;
  pp.n = 2;
  pp.substeps_per_cycle = 10;
  mrm::sim::Plant plant(pp);
  mrm::sim::VecN q0(2), qd0(2), tau(2);
  q0 << 0.1, -0.2;
  qd0 << 0.05, 0.0;
  tau << 0.01, -0.005;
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
  state.counters["substeps"] = pp.substeps_per_cycle;
}
BENCHMARK(BM_PlantAdvance2Joint);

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

}  // namespace
