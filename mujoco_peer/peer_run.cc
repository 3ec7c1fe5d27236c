// SPDX-License-Identifier: Apache-2.0
// The two simulators under one torque sequence (peer_run.h).
#include "mujoco_peer/peer_run.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "mujoco_peer/mujoco_arm.h"
#include "sim_bus/plant.h"

namespace mrm::mujoco_peer {

double torque(int i, int k, double period_s, double amplitude_nm) {
  const double t = k * period_s;
  return amplitude_nm * std::sin(2.0 * M_PI * (0.4 + 0.3 * i) * t + i);
}

namespace {

double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Runs the plant; record (not null) gets q after every period.
void run_plant(const sim::PlantParams& p, double period_s, int periods, double amplitude_nm,
               Trajectory* record) {
  sim::Plant plant(p);
  sim::VecN q0 = sim::VecN::Zero(p.n);
  q0[0] = -M_PI / 2;
  plant.reset(q0, sim::VecN::Zero(p.n));
  const auto no_contact = [](double, int) { return 0.0; };
  sim::VecN tau = sim::VecN::Zero(p.n);
  for (int k = 0; k < periods; ++k) {
    for (int i = 0; i < p.n; ++i) tau[i] = torque(i, k, period_s, amplitude_nm);
    plant.advance(tau, period_s, k * period_s, no_contact);
    if (record) {
      for (int i = 0; i < p.n; ++i) record->q.push_back(plant.state().q[i]);
    }
  }
}

void run_mujoco(MujocoArm* arm, int n, double period_s, int periods, double amplitude_nm,
                Trajectory* record) {
  const std::vector<double> zero(n, 0.0);
  std::vector<double> q0(n, 0.0);
  q0[0] = -M_PI / 2;
  arm->reset(q0.data(), zero.data());
  std::vector<double> tau(n);
  for (int k = 0; k < periods; ++k) {
    for (int i = 0; i < n; ++i) tau[i] = torque(i, k, period_s, amplitude_nm);
    arm->advance(tau.data(), period_s);
    if (record) record->q.insert(record->q.end(), arm->q(), arm->q() + n);
  }
}

}  // namespace

Trajectory plant_trajectory(const sim::PlantParams& p, double period_s, int periods,
                            double amplitude_nm) {
  Trajectory t;
  run_plant(p, period_s, periods, amplitude_nm, &t);
  return t;
}

Trajectory mujoco_trajectory(const sim::PlantParams& p, const MjcfOptions& options, double period_s,
                             int periods, double amplitude_nm, std::string* error) {
  Trajectory t;
  const auto arm = MujocoArm::create(p, options, error);
  if (arm) run_mujoco(arm.get(), p.n, period_s, periods, amplitude_nm, &t);
  return t;
}

double max_deviation(const Trajectory& a, const Trajectory& b) {
  double worst = 0.0;
  const size_t n = std::min(a.q.size(), b.q.size());
  for (size_t k = 0; k < n; ++k) worst = std::max(worst, std::fabs(a.q[k] - b.q[k]));
  return a.q.size() == b.q.size() ? worst : INFINITY;
}

Cost cpu_cost(const sim::PlantParams& p, const MjcfOptions& options, double period_s, int periods,
              double amplitude_nm, int repeats) {
  std::string error;
  const auto arm = MujocoArm::create(p, options, &error);
  std::vector<double> plant_s, mujoco_s;
  for (int r = 0; r < repeats && arm; ++r) {
    double t0 = thread_cpu_s();
    run_plant(p, period_s, periods, amplitude_nm, nullptr);
    plant_s.push_back(thread_cpu_s() - t0);
    t0 = thread_cpu_s();
    run_mujoco(arm.get(), p.n, period_s, periods, amplitude_nm, nullptr);
    mujoco_s.push_back(thread_cpu_s() - t0);
  }
  Cost c;
  if (plant_s.empty()) return c;
  const double seconds = periods * period_s;
  c.plant_s = median(plant_s) / seconds;
  c.mujoco_s = median(mujoco_s) / seconds;
  return c;
}

}  // namespace mrm::mujoco_peer
