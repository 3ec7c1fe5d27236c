// SPDX-License-Identifier: Apache-2.0
// Rigid-body dynamics of the chain for any n <= kMaxJoints, gravity -y: the
// mass matrix M(q), the Coriolis/centrifugal bias C(q, qd) qd and gravity G(q).
// chain_terms: the planar closed form for parallel axes (the plant's fast
// path). arm_terms: any axes (plant_params.h, JointAxis), by the
// composite-rigid-body algorithm and recursive Newton-Euler in world
// coordinates, with the rotors as extra bodies. Both O(n^2), no heap.
#pragma once

#include <Eigen/Core>

#include "sim_bus/plant_params.h"

namespace mrm::sim {

using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxJoints, 1>;
using MatN =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kMaxJoints, 2 * kMaxJoints>;

struct ChainTerms {
  MatN mass;  // M_L(q), n x n
  VecN bias;  // C(q, qd) qd + G(q)
};

// Fills terms for the links of p (the rotors are added by the plant); any
// axes (through arm_terms when they are not all parallel).
void chain_terms(const PlantParams& p, const VecN& q, const VecN& qd, ChainTerms* out) noexcept;

// The planar closed form on plain arrays (the plant's inner loop), for
// parallel axes only (the axis fields are not read): q, qd of length p.n;
// mass is row-major with row stride kMaxJoints (both triangles filled),
// bias of length p.n.
void chain_terms(const PlantParams& p, const double* q, const double* qd,
                 double (*mass)[kMaxJoints], double* bias) noexcept;

// The same, the mass's lower triangle only, each entry plus add's (row
// stride 2 kMaxJoints: the plant's constant rotor inertia R): one store an
// entry where the plant would fill both triangles and add R after.
void chain_terms_lower(const PlantParams& p, const double* q, const double* qd,
                       const double (*add)[2 * kMaxJoints], double (*mass)[kMaxJoints],
                       double* bias) noexcept;

// True when every joint after the first is JointAxis::kParallel.
bool all_axes_parallel(const PlantParams& p) noexcept;

// The rotors (eq. (1)): rotor i sits on link i-1 (its stator, mass and
// transverse inertia are part of link i-1) and spins about z_i at
//   s_i = gamma_i thetad_i + z_i' omega_{i-1}
// (omega_{i-1}: link i-1's angular velocity, 0 for the base), kinetic energy
// 1/2 Im_i s_i^2. For parallel axes z_i' omega_{i-1} = sum_{j<i} qd_j and the
// rotor inertia is the constant R = sum Im a_i a_i'; for general axes
// a_i = gamma_i e_i + sum_{j<i} (z_i' z_j) e_j depends on q and dR/dq gives
// velocity products. arm_terms gets them by treating each rotor as a massless
// body with inertia Im_i z_i z_i' on link i-1 in the recursions.
enum class ArmRotors {
  kNone,    // links only: M_L(q) and the links' bias
  kRigid,   // theta = q: mass M_L + R(q), bias with the rotors' terms
  kSpring,  // [q; theta] coordinates, the q block and the couplings (below)
};

struct ArmTerms {
  // kNone: M_L. kRigid: M_L + R(q). kSpring: the [q, q] block, M_L plus each
  // rotor's inertia carried by the joints before it, sum Im_i b_i b_i',
  // b_i = sum_{j<i} (z_i' z_j) e_j. Row stride kMaxJoints, both triangles.
  double mass[kMaxJoints][kMaxJoints];
  // The q rows of C qd + G (with the rotors' gyroscopic terms unless kNone).
  double bias[kMaxJoints];
  // z_i' z_j for j < i (row i, 0 elsewhere). The spring model's [theta_i, q_j]
  // mass entry is Im_i gamma_i z_i' z_j.
  double axis_dot[kMaxJoints][kMaxJoints];
  // ds_i/dt at qdd = thetadd = 0: z_i' (domega_{i-1}/dt at qdd = 0). The rotor
  // spins up at ds_i/dt = gamma_i thetadd_i + sum_{j<i} (z_i' z_j) qdd_j +
  // spin_accel_i; the spring model's theta_i bias is Im_i gamma_i spin_accel_i.
  double spin_accel[kMaxJoints];
};

// q, qd of length p.n; thetad (the link-equivalent rotor velocities) only for
// kSpring (kRigid uses qd, kNone none).
void arm_terms(const PlantParams& p, const double* q, const double* qd, const double* thetad,
               ArmRotors rotors, ArmTerms* out) noexcept;

}  // namespace mrm::sim
