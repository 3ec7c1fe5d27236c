// Rigid-body dynamics of a planar chain with parallel joint axes, gravity in
// the plane (-y), for any n <= kMaxJoints: M_L(q), the Coriolis/centrifugal
// bias C(q, qd) qd and gravity G(q). O(n^2) closed form, no heap.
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

// Fills terms for the links of p (the rotors are added by the plant).
void chain_terms(const PlantParams& p, const VecN& q, const VecN& qd, ChainTerms* out) noexcept;

// The same on plain arrays (the plant's inner loop): q, qd of length p.n;
// mass is row-major with row stride kMaxJoints (both triangles filled),
// bias of length p.n.
void chain_terms(const PlantParams& p, const double* q, const double* qd,
                 double (*mass)[kMaxJoints], double* bias) noexcept;

}  // namespace mrm::sim
