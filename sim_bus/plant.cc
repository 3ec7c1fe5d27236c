#include "sim_bus/plant.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace mrm::sim {

Plant::Plant(const PlantParams& p) : p_(p) {
  VecN zero = VecN::Zero(p.n);
  reset(zero, zero);
  spring_damping_.setZero(p.n);
  for (int i = 0; i < p.n; ++i) {
    const JointPlantParams& j = p.joints[i];
    const double rotor = j.rotor_inertia_kgm2 * j.gear_ratio * j.gear_ratio;
    spring_damping_[i] =
        2.0 * p.spring_damping_ratio * std::sqrt(p.spring_stiffness_nm_per_rad * rotor);
  }
}

void Plant::reset(const VecN& q0, const VecN& qd0) {
  s_.q = q0;
  s_.qd = qd0;
  s_.theta = q0;
  s_.thetad = qd0;
  tau_sensor_.setZero(p_.n);
}

double Plant::friction(const TrueFriction& f, double v, double q) {
  return f.bf_nms_per_rad * v +
         (f.fc_nm + f.fs_nm * std::exp(-f.ftau_s2_per_rad2 * v * v)) *
             std::tanh(v / f.stiction_v_rad_s) +
         f.fq_amplitude_nm * std::sin(f.fq_wavenumber * q);
}

void Plant::derivative(const PlantState& x, const VecN& tau, const VecN& dist, Deriv* d,
                       VecN* tau_sensor) const {
  const int n = p_.n;
  const bool mode_b = p_.disturbance_mode == DisturbanceMode::kB;
  ChainTerms links;
  chain_terms(p_, x.q, x.qd, &links);
  // Rotor i spins at gamma_i thetad_i + sum_{j<i} qd_j (its stator rides on link i-1).
  if (p_.sensor_model == SensorModel::kRigid) {
    // theta = q: one n x n system, (M_L + R) qdd = gamma (tau - f - d_B) + d_A - bias.
    MatN m = links.mass;
    VecN rhs(n), drive(n);
    for (int i = 0; i < n; ++i) {
      const JointPlantParams& j = p_.joints[i];
      const double motor = tau[i] - friction(j.friction, x.qd[i], x.q[i]) - (mode_b ? dist[i] : 0.0);
      drive[i] = j.gear_ratio * motor;
      rhs[i] = drive[i] - links.bias[i] + (mode_b ? 0.0 : dist[i]);
      // R = sum_i Im a_i a_i^T, a_i = gamma_i e_i + sum_{j<i} e_j.
      const double im = j.rotor_inertia_kgm2;
      for (int a = 0; a <= i; ++a) {
        const double ca = (a == i) ? j.gear_ratio : 1.0;
        for (int b = 0; b <= i; ++b) {
          const double cb = (b == i) ? j.gear_ratio : 1.0;
          m(a, b) += im * ca * cb;
        }
      }
    }
    const VecN qdd = m.llt().solve(rhs);
    d->dq = x.qd;
    d->dqd = qdd;
    d->dth = x.qd;
    d->dthd = qdd;
    if (tau_sensor) {
      tau_sensor->resize(n);
      double prior = 0.0;  // sum_{j<i} qdd_j
      for (int i = 0; i < n; ++i) {
        const JointPlantParams& j = p_.joints[i];
        (*tau_sensor)[i] =
            drive[i] - j.rotor_inertia_kgm2 * j.gear_ratio * (j.gear_ratio * qdd[i] + prior);
        prior += qdd[i];
      }
    }
    return;
  }
  // Stiff spring: 2n system in [q; theta].
  MatN m = MatN::Zero(2 * n, 2 * n);
  m.topLeftCorner(n, n) = links.mass;
  VecN rhs(2 * n), ts(n);
  for (int i = 0; i < n; ++i) {
    const JointPlantParams& j = p_.joints[i];
    const double im = j.rotor_inertia_kgm2, g = j.gear_ratio;
    for (int a = 0; a < i; ++a) {
      for (int b = 0; b < i; ++b) m(a, b) += im;
      m(a, n + i) += im * g;
      m(n + i, a) += im * g;
    }
    m(n + i, n + i) += im * g * g;
    ts[i] = p_.spring_stiffness_nm_per_rad * (x.theta[i] - x.q[i]) +
            spring_damping_[i] * (x.thetad[i] - x.qd[i]);
    const double motor =
        tau[i] - friction(j.friction, x.thetad[i], x.theta[i]) - (mode_b ? dist[i] : 0.0);
    rhs[i] = ts[i] - links.bias[i] + (mode_b ? 0.0 : dist[i]);
    rhs[n + i] = g * motor - ts[i];
  }
  const VecN acc = m.llt().solve(rhs);
  d->dq = x.qd;
  d->dqd = acc.head(n);
  d->dth = x.thetad;
  d->dthd = acc.tail(n);
  if (tau_sensor) *tau_sensor = ts;
}

}  // namespace mrm::sim
