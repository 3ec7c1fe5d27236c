// SPDX-License-Identifier: Apache-2.0
// Plant: its setup (the kind of model, the constant rotor terms), the state,
// and what every period ends with: the sensor torque at the new state.
#include "sim_bus/plant.h"

#include <cmath>

namespace mrm::sim {

Plant::Plant(const PlantParams& p, Dynamics dynamics)
    : p_(p), n_(p.n), general_(dynamics == Dynamics::kGeneral || !all_axes_parallel(p)) {
  const int n = n_;
  mode_b_ = p.disturbance_mode == DisturbanceMode::kB;
  rosenbrock_ = p.integrator == PlantParams::Integrator::kRosenbrock2;
  if (p.sensor_model == SensorModel::kSpring) {
    kind_ = Kind::kSpring;
  } else {
    kind_ = (n == 2 && !general_) ? Kind::kRigid2 : Kind::kRigidN;
  }
  dim_ = (kind_ == Kind::kSpring) ? 4 * n : 2 * n;
  for (auto& row : rotor_) {
    for (double& v : row) v = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    const JointPlantParams& j = p.joints[i];
    gear_[i] = j.gear_ratio;
    rotor_im_[i] = j.rotor_inertia_kgm2;
    const double rotor = j.rotor_inertia_kgm2 * j.gear_ratio * j.gear_ratio;
    spring_damping_[i] =
        2.0 * p.spring_damping_ratio * std::sqrt(p.spring_stiffness_nm_per_rad * rotor);
    const double im = j.rotor_inertia_kgm2, g = j.gear_ratio;
    if (general_) continue;  // R(q) comes with arm_terms
    if (kind_ == Kind::kSpring) {
      // Rotor i spins at gamma_i thetad_i + sum_{j<i} qd_j: [q; theta] coordinates.
      for (int a = 0; a < i; ++a) {
        for (int b = 0; b < i; ++b) rotor_[a][b] += im;
        rotor_[a][n + i] += im * g;
        rotor_[n + i][a] += im * g;
      }
      rotor_[n + i][n + i] += im * g * g;
    } else {
      // theta = q: R = sum_i Im a_i a_i^T, a_i = gamma_i e_i + sum_{j<i} e_j.
      for (int a = 0; a <= i; ++a) {
        const double ca = (a == i) ? g : 1.0;
        for (int b = 0; b <= i; ++b) {
          const double cb = (b == i) ? g : 1.0;
          rotor_[a][b] += im * ca * cb;
        }
      }
    }
  }
  if (n == 2 && !general_) {
    const JointPlantParams& a = p.joints[0];
    const JointPlantParams& b = p.joints[1];
    const double m2lc2sq = b.link_mass_kg * b.link_com_m * b.link_com_m;
    // The spring model adds its rotor terms in [q; theta] itself (plant_spring.cc).
    const bool rigid = kind_ == Kind::kRigid2;
    k1_ = b.link_mass_kg * a.link_length_m * b.link_com_m;
    k0_ = a.link_inertia_kgm2 + a.link_mass_kg * a.link_com_m * a.link_com_m + b.link_inertia_kgm2 +
          b.link_mass_kg * a.link_length_m * a.link_length_m + m2lc2sq +
          (rigid ? rotor_[0][0] : 0.0);
    k2_ = b.link_inertia_kgm2 + m2lc2sq + (rigid ? rotor_[0][1] : 0.0);
    k3_ = b.link_inertia_kgm2 + m2lc2sq + (rigid ? rotor_[1][1] : 0.0);
    g1_ = p.gravity_m_s2 * (a.link_mass_kg * a.link_com_m + b.link_mass_kg * a.link_length_m);
    g2_ = p.gravity_m_s2 * b.link_mass_kg * b.link_com_m;
  }
  drift_friction(0.0);
  VecN zero = VecN::Zero(n);
  reset(zero, zero);
}

void Plant::reset(const VecN& q0, const VecN& qd0) {
  const int n = n_;
  start_terms_valid_ = false;
  for (int i = 0; i < n; ++i) {
    x_[i] = q0[i];
    x_[n + i] = qd0[i];
    if (kind_ == Kind::kSpring) {
      x_[2 * n + i] = q0[i];
      x_[3 * n + i] = qd0[i];
    }
  }
  s_.q.resize(n);
  s_.qd.resize(n);
  s_.theta.resize(n);
  s_.thetad.resize(n);
  publish();
  tau_sensor_.setZero(n);
}

void Plant::publish() {
  const int n = n_;
  const int rotor = (kind_ == Kind::kSpring) ? 2 * n : 0;  // theta = q when rigid
  for (int i = 0; i < n; ++i) {
    s_.q[i] = x_[i];
    s_.qd[i] = x_[n + i];
    s_.theta[i] = x_[rotor + i];
    s_.thetad[i] = x_[rotor + n + i];
  }
}

void Plant::resample_sensor(const VecN& tau, const VecN& dist) {
  double u[kMaxJoints], d[kMaxJoints], dx[kMaxDim];
  for (int i = 0; i < n_; ++i) {
    u[i] = tau[i];
    d[i] = dist[i];
  }
  tau_sensor_.resize(n_);
  derivative(x_, u, d, dx, tau_sensor_.data());
}

void Plant::finish_advance(const double* tau, const double* dist_end) {
  double dx[kMaxDim];
  if (rosenbrock_ &&
      kind_ != Kind::kSpring) {  // keep the terms for the next step, which starts here
    rigid_terms(x_, true, &start_terms_);
    start_terms_valid_ = true;
    rigid_motion(start_terms_, x_, tau, dist_end, dx, tau_sensor_.data());
  } else if (kind_ == Kind::kSpring) {  // the spring's torque is the state's alone
    const int n = n_;
    for (int i = 0; i < n; ++i) {
      tau_sensor_[i] = spring_torque(i, x_);
    }
  } else {
    derivative(x_, tau, dist_end, dx, tau_sensor_.data());
  }
  publish();
}

void Plant::derivative(const double* x, const double* tau, const double* dist, double* dx,
                       double* tau_sensor) const {
  switch (kind_) {
    case Kind::kRigid2:
    case Kind::kRigidN: {
      RigidTerms t;
      rigid_terms(x, false, &t);
      rigid_motion(t, x, tau, dist, dx, tau_sensor);
      return;
    }
    case Kind::kSpring:
      derivative_spring(x, tau, dist, dx, tau_sensor);
      return;
  }
}

}  // namespace mrm::sim
