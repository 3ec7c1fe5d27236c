// SPDX-License-Identifier: Apache-2.0
// The motor torque a bench needs to follow its desired trajectories: the
// rigid plant's inverse dynamics along q_d(t), with the rotors,
//   tau_i = ([M_L(q) + R(q)] qdd + C(q, qd) qd + G(q))_i / gamma_i + f_i(qd_i, q_i)
// (arm_terms with ArmRotors::kRigid, the true friction of plant_friction.cc),
// against the controller's tau_max. Computed, not simulated: it says whether a
// trajectory is the motor's limit before any law is blamed for it. The human
// contact adds up to its bound at the motor (disturbance_bound_nm times the
// joint's disturbance_gain, / gamma in mode A), at any time, so the worst case
// is the sum. A spring sensor passes the same torque below its resonance: the
// figure is the rigid one.
#pragma once

#include <string>
#include <vector>

#include "sim_bus/bench_config.h"
#include "sim_bus/chain_dynamics.h"

namespace mrm::sim {

struct JointTorqueNeed {
  double peak_nm = 0;           // max over the run of |tau_i(t)|, the trajectory alone
  double peak_t_s = 0;          // when
  double dynamics_nm = 0;       // at that time: ([M + R] qdd + C qd + G)_i / gamma_i
  double friction_nm = 0;       // at that time: f_i
  double dynamics_peak_nm = 0;  // max over the run of the dynamics part alone
  double contact_nm = 0;        // the human contact's bound at the motor
  double tau_max_nm = 0;        // the controller's limit in the situation's condition
  double worst_nm() const { return peak_nm + contact_nm; }
};

// The motor torques that give the rigid plant of p the accelerations qdd at
// (q, qd), without contact: tau (length p.n); dynamics (optional) the
// ([M + R] qdd + C qd + G)_i / gamma_i part. rotors kNone leaves the rotors
// out (a test's contrast).
void motor_torque(const PlantParams& p, const double* q, const double* qd, const double* qdd,
                  double* tau, double* dynamics = nullptr, ArmRotors rotors = ArmRotors::kRigid);

// One per joint of bench for situation sit, sampled every dt_s over its
// duration, with joint i's trajectory_scale multiplied by scale[i] (empty: 1).
std::vector<JointTorqueNeed> torque_need(const BenchConfig& bench, const Situation& sit,
                                         double dt_s, const std::vector<double>& scale = {});

// The largest factor c in [0, c_max] on the amplitudes of the joints in
// `scaled` (0-based; scale[j] = c for those, 1 for the others) at which joint
// i's worst case stays within its tau_max in every situation of the bench, to
// within tol; 0 when not even c = 0 fits (friction and contact alone exceed
// it). Bisection: the need grows with the amplitude (inertia ~ c, velocity
// products ~ c^2, friction with |qd| once past the Stribeck dip).
double largest_amplitude_factor(const BenchConfig& bench, int joint, const std::vector<int>& scaled,
                                double dt_s, double c_max, double tol);

}  // namespace mrm::sim
