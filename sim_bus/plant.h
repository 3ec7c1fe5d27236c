// The simulated manipulator: links (chain_dynamics), a rotor behind a
// reduction per joint with the rotor coupling (IDC), true Stribeck friction at
// the rotor, and a joint torque sensor that is either rigid (the paper's
// Assumption 1: theta = q, the sensor torque is algebraic) or a stiff spring.
// Kinetic energy  1/2 qd' M_L qd + sum 1/2 Im (gamma thd_i + sum_{j<i} qd_j)^2
// gives the paper's eq. (1) by Lagrange's equations. RK4 with the motor torque
// held over the control period (zero-order hold of the amplifier).
#pragma once

#include "sim_bus/chain_dynamics.h"
#include "sim_bus/plant_params.h"

namespace mrm::sim {

struct PlantState {
  VecN q, qd;          // link angles and velocities
  VecN theta, thetad;  // link-equivalent rotor angles (spring model only; = q when rigid)
};

class Plant {
 public:
  explicit Plant(const PlantParams& p);
  void reset(const VecN& q0, const VecN& qd0);
  // Advances one control period h with motor torques tau (motor side, held) and
  // the human-contact torque given by disturbance(t, i) (link side in mode A,
  // motor side in mode B).
  template <typename Disturbance>
  void advance(const VecN& tau, double h, double t0, const Disturbance& disturbance);
  // True joint-torque-sensor torque (link side) at the current state, under
  // the torque held over the last interval.
  const VecN& sensor_torque() const { return tau_sensor_; }
  // Recomputes the sensor torque at the current state for a held torque.
  void resample_sensor(const VecN& tau, const VecN& dist) {
    Deriv unused;
    derivative(s_, tau, dist, &unused, &tau_sensor_);
  }
  const PlantState& state() const { return s_; }
  const PlantParams& params() const { return p_; }
  // True friction (motor side) at link-equivalent rotor velocity v, angle q.
  static double friction(const TrueFriction& f, double v, double q);

 private:
  struct Deriv {
    VecN dq, dqd, dth, dthd;
  };
  void derivative(const PlantState& x, const VecN& tau, const VecN& dist, Deriv* d,
                  VecN* tau_sensor) const;
  PlantParams p_;
  PlantState s_;
  VecN tau_sensor_;
  VecN spring_damping_;
};

template <typename Disturbance>
void Plant::advance(const VecN& tau, double h, double t0, const Disturbance& disturbance) {
  const int n = p_.n;
  const int steps = p_.substeps_per_cycle;
  const double dt = h / steps;
  VecN dist(n), dist_mid(n), dist_end(n);
  Deriv k1, k2, k3, k4;
  PlantState x;
  for (int step = 0; step < steps; ++step) {
    const double t = t0 + step * dt;
    for (int i = 0; i < n; ++i) {
      dist[i] = disturbance(t, i);
      dist_mid[i] = disturbance(t + 0.5 * dt, i);
      dist_end[i] = disturbance(t + dt, i);
    }
    auto stage = [&](const Deriv& k, double a) {
      x.q = s_.q + a * k.dq;
      x.qd = s_.qd + a * k.dqd;
      x.theta = s_.theta + a * k.dth;
      x.thetad = s_.thetad + a * k.dthd;
    };
    derivative(s_, tau, dist, &k1, nullptr);
    stage(k1, 0.5 * dt);
    derivative(x, tau, dist_mid, &k2, nullptr);
    stage(k2, 0.5 * dt);
    derivative(x, tau, dist_mid, &k3, nullptr);
    stage(k3, dt);
    derivative(x, tau, dist_end, &k4, nullptr);
    const double w = dt / 6.0;
    s_.q += w * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
    s_.qd += w * (k1.dqd + 2.0 * k2.dqd + 2.0 * k3.dqd + k4.dqd);
    s_.theta += w * (k1.dth + 2.0 * k2.dth + 2.0 * k3.dth + k4.dth);
    s_.thetad += w * (k1.dthd + 2.0 * k2.dthd + 2.0 * k3.dthd + k4.dthd);
  }
  // Sample the sensor at the end of the interval under the held torque.
  VecN dist_now(n);
  for (int i = 0; i < n; ++i) dist_now[i] = disturbance(t0 + h, i);
  resample_sensor(tau, dist_now);
}

}  // namespace mrm::sim
