// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/torque_need.h"

#include <algorithm>
#include <cmath>

#include "firmware/control/trajectory.h"
#include "sim_bus/plant.h"

namespace mrm::sim {

namespace {

// The contact's largest torque before the joint's gain: its largest
// handshake or pulse amplitude (the situations' events do not overlap).
double contact_bound_nm(const BenchConfig& bench, const Situation& sit) {
  const Contacts& c = bench.contacts_of(sit);
  double bound = 0;
  for (const HandshakeSpec& h : c.handshakes) bound = std::max(bound, h.amplitude_nm);
  for (const PulseTrainSpec& p : c.pulses) bound = std::max(bound, p.amplitude_nm);
  for (const PushSpec& p : c.pushes) bound = std::max(bound, std::fabs(p.amplitude_nm));
  return bound;
}

}  // namespace

void motor_torque(const PlantParams& p, const double* q, const double* qd, const double* qdd,
                  double* tau, double* dynamics, ArmRotors rotors) {
  ArmTerms terms;
  arm_terms(p, q, qd, nullptr, rotors, &terms);
  for (int i = 0; i < p.n; ++i) {
    double force = terms.bias[i];
    for (int l = 0; l < p.n; ++l) force += terms.mass[i][l] * qdd[l];
    const double dyn = force / p.joints[i].gear_ratio;
    if (dynamics) dynamics[i] = dyn;
    tau[i] = dyn + Plant::friction(p.joints[i].friction, qd[i], q[i]);
  }
}

std::vector<JointTorqueNeed> torque_need(const BenchConfig& bench, const Situation& sit,
                                         double dt_s, const std::vector<double>& scale) {
  const PlantParams& p = bench.plant;
  const int n = p.n;
  std::vector<control::SineTrajectory> traj(n);
  std::vector<JointTorqueNeed> need(n);
  const double contact = contact_bound_nm(bench, sit);
  const bool mode_b = p.disturbance_mode == DisturbanceMode::kB;
  for (int i = 0; i < n; ++i) {
    const arm::ArmJoint& j = bench.joints[i];
    const auto& terms = sit.trajectories[j.trajectory_of_joint - 1];
    const double s = scale.empty() ? 1.0 : scale[i];
    traj[i].set(terms.data(), static_cast<int>(terms.size()), j.trajectory_scale * s);
    const double gain = p.joints[i].disturbance_gain;
    need[i].contact_nm = contact * gain / (mode_b ? 1.0 : p.joints[i].gear_ratio);
    need[i].tau_max_nm = bench.control.at(sit.condition)[i].tau_max_nm;
  }
  double q[kMaxJoints], qd[kMaxJoints], qdd[kMaxJoints], tau[kMaxJoints], dyn[kMaxJoints];
  const long steps = std::lround(sit.duration_s / dt_s);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt_s;
    for (int i = 0; i < n; ++i) {
      const control::JointReference r = traj[i].evaluate(t);
      q[i] = r.q;
      qd[i] = r.qd;
      qdd[i] = r.qdd;
    }
    motor_torque(p, q, qd, qdd, tau, dyn);
    for (int i = 0; i < n; ++i) {
      need[i].dynamics_peak_nm = std::max(need[i].dynamics_peak_nm, std::fabs(dyn[i]));
      if (std::fabs(tau[i]) > need[i].peak_nm) {
        need[i].peak_nm = std::fabs(tau[i]);
        need[i].peak_t_s = t;
        need[i].dynamics_nm = dyn[i];
        need[i].friction_nm = tau[i] - dyn[i];
      }
    }
  }
  return need;
}

double largest_amplitude_factor(const BenchConfig& bench, int joint, const std::vector<int>& scaled,
                                double dt_s, double c_max, double tol) {
  auto fits = [&](double c) {
    std::vector<double> scale(bench.plant.n, 1.0);
    for (int j : scaled) scale[j] = c;
    for (const auto& [name, sit] : bench.situations) {
      const JointTorqueNeed need = torque_need(bench, sit, dt_s, scale)[joint];
      if (need.worst_nm() > need.tau_max_nm) return false;
    }
    return true;
  };
  if (fits(c_max)) return c_max;
  if (!fits(0.0)) return 0.0;
  double lo = 0.0, hi = c_max;
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace mrm::sim
