// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/simulated_modules.h"

#include "firmware/control/math.h"

namespace mrm::sim {

SimulatedModules::SimulatedModules(const BenchConfig& bench, const Situation& situation,
                                   uint64_t seed)
    : n_(bench.plant.n),
      h_(bench.period_s),
      pp_(bench.plant),
      plant_(bench.plant),
      dist_(bench.contacts_of(situation).handshakes, bench.contacts_of(situation).pulses, seed,
            bench.contacts_of(situation).pushes) {
  for (int i = 0; i < n_; ++i) {
    sensors_.emplace_back(pp_.sensors, seed * 1000003ULL + static_cast<uint64_t>(i) * 7919ULL + 1);
    traj_.push_back(joint_trajectory(bench, situation, i));
  }
  // Start on the trajectory, moving with it: no transient from a step.
  VecN q0(n_), qd0(n_);
  for (int i = 0; i < n_; ++i) {
    const control::JointReference r = traj_[i].evaluate(0.0);
    q0[i] = r.q;
    qd0[i] = r.qd;
  }
  plant_.reset(q0, qd0);
  readings_.resize(n_);
  const std::vector<control::JointControlParams>& ctl = bench.control.at(situation.condition);
  for (int i = 0; i < n_; ++i) {
    tau_limit_.push_back(ctl[i].tau_max_nm);
    readings_[i].has_motor_encoder = ctl[i].position_sensors != control::PositionSensors::kLink;
  }
  // The first torque sample: the plant under zero torque at t = 0.
  VecN zero = VecN::Zero(n_), d0(n_);
  for (int i = 0; i < n_; ++i) d0[i] = disturbance_at(0.0, i);
  plant_.resample_sensor(zero, d0);
  sample();
}

double SimulatedModules::disturbance_at(double t, int i) const {
  return pp_.joints[i].disturbance_gain * dist_(t);
}

void SimulatedModules::sample() {
  const PlantState& s = plant_.state();
  for (int i = 0; i < n_; ++i) {
    readings_[i].encoder_rad = sensors_[i].encoder(s.q[i]);
    readings_[i].tau_sensor_nm = sensors_[i].torque(plant_.sensor_torque()[i]);
    readings_[i].theta_rad = s.theta[i];  // = q on the rigid sensor
  }
}

void SimulatedModules::hrt_apply(const double* tau_nm, const double* x3,
                                 CycleRecord* record) noexcept {
  const double t = time_s();
  const PlantState& s = plant_.state();
  // The contact profile once per distinct time, not once per joint: every
  // joint sees its gain times the same dist_(t) (disturbance_at), and the
  // record and the plant's substeps ask for the same times joint by joint.
  double cached_t = t, cached = dist_(t);
  const auto disturbance = [&](double tt, int i) {
    if (tt != cached_t) {
      cached_t = tt;
      cached = dist_(tt);
    }
    return pp_.joints[i].disturbance_gain * cached;
  };
  if (record) {
    record->t = t;
    record->n = n_;
    for (int i = 0; i < n_; ++i) {
      const control::JointReference r = traj_[i].evaluate(t);
      JointCycle& j = record->joint[i];
      j.q = s.q[i];
      j.q_des = r.q;
      j.qdot = s.qd[i];
      j.qdot_des = r.qd;
      j.tau_nm = tau_nm[i];
      j.tau_sensor_nm = readings_[i].tau_sensor_nm;
      j.encoder_rad = readings_[i].encoder_rad;
      j.x3 = x3 ? x3[i] : 0.0;
      j.disturbance_nm = disturbance(t, i);
      j.saturated = std::fabs(tau_nm[i]) >= tau_limit_[i] * (1.0 - 1e-9);
    }
  }
  // The amplifier clips at its limit like the controller does.
  VecN tau(n_);
  for (int i = 0; i < n_; ++i) tau[i] = control::clip(tau_nm[i], tau_limit_[i]);
  plant_.advance(tau, h_, t, disturbance);
  ++k_;
  sample();
}

}  // namespace mrm::sim
