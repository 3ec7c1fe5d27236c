// SPDX-License-Identifier: Apache-2.0
// The plant's rigid-body terms (sim_bus/chain_dynamics.h) against an
// independent implementation, Orocos KDL (Debian liborocos-kdl-dev): the
// links' mass matrix, Coriolis/centrifugal and gravity terms on random arms
// and states, planar (parallel axes: chain_terms' closed form and arm_terms)
// and spatial (random parallel / perpendicular axes: arm_terms). KDL does
// not model the paper's rotors (eq. (1): each spins at gamma thetad + z'
// omega of the link before); their terms are checked against the Lagrangian
// of their kinetic energy, built from KDL's kinematics (the joint axes) and
// differentiated numerically. Deterministic: a fixed seed.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "sim_bus/chain_dynamics.h"
#include "tests/dynamics_reference/random_arms.h"

namespace mrm::sim {
namespace {

using reference::max_abs;
using reference::random_arm;
using reference::random_state;

constexpr int kStates = 200;  // random arms x states per case

// The same arm as a KDL chain: segment i turns about its z, its tip is at
// (l_i, 0, 0) turned as joint i+1's axis option says (-90 degrees about x
// for kPerpendicular), its body a rod along x: mass m, centre at (lc, 0, 0),
// inertia I about the centre's y and z, 0 about x (in the joint's frame).
KDL::Chain kdl_chain(const PlantParams& p) {
  KDL::Chain chain;
  for (int i = 0; i < p.n; ++i) {
    const JointPlantParams& j = p.joints[i];
    const bool turn_next = i + 1 < p.n && p.joints[i + 1].axis == JointAxis::kPerpendicular;
    const KDL::Frame tip(turn_next ? KDL::Rotation::RotX(-M_PI / 2) : KDL::Rotation::Identity(),
                         KDL::Vector(j.link_length_m, 0.0, 0.0));
    const KDL::RigidBodyInertia body(
        j.link_mass_kg, KDL::Vector(j.link_com_m, 0.0, 0.0),
        KDL::RotationalInertia(0.0, j.link_inertia_kgm2, j.link_inertia_kgm2, 0.0, 0.0, 0.0));
    // KDL's dynamics take a segment's inertia in its tip frame.
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), tip, tip.Inverse() * body));
  }
  return chain;
}

struct Reference {
  std::vector<std::vector<double>> mass;
  std::vector<double> coriolis, gravity;
};

Reference kdl_terms(const PlantParams& p, const std::vector<double>& q,
                    const std::vector<double>& qd) {
  const KDL::Chain chain = kdl_chain(p);
  KDL::ChainDynParam dyn(chain, KDL::Vector(0.0, -p.gravity_m_s2, 0.0));
  const unsigned n = chain.getNrOfJoints();
  KDL::JntArray jq(n), jqd(n), c(n), g(n);
  KDL::JntSpaceInertiaMatrix m(n);
  for (unsigned i = 0; i < n; ++i) {
    jq(i) = q[i];
    jqd(i) = qd[i];
  }
  EXPECT_EQ(dyn.JntToMass(jq, m), 0);
  EXPECT_EQ(dyn.JntToCoriolis(jq, jqd, c), 0);
  EXPECT_EQ(dyn.JntToGravity(jq, g), 0);
  Reference r;
  r.mass.assign(n, std::vector<double>(n));
  r.coriolis.resize(n);
  r.gravity.resize(n);
  for (unsigned i = 0; i < n; ++i) {
    r.coriolis[i] = c(i);
    r.gravity[i] = g(i);
    for (unsigned k = 0; k < n; ++k) r.mass[i][k] = m(i, k);
  }
  return r;
}

// Worst relative errors over the cases: |a - b| / (the reference's largest
// entry of the same kind), the scale that makes a relative figure of a
// matrix with near-zero entries meaningful.
struct Worst {
  double mass = 0.0, bias = 0.0;
  void add(double* w, double err) { *w = std::max(*w, err); }
};

// Links only: arm_terms(kNone) and, for parallel axes, chain_terms' planar
// closed form, against KDL's M(q) and C(q, qd) qd + G(q).
void compare_links(bool spatial, double tol, const char* what) {
  std::mt19937 rng(spatial ? 0x5A71A1 : 0x91A4A5);
  Worst worst, planar;
  for (int s = 0; s < kStates; ++s) {
    const int n = 1 + s % 7;
    const PlantParams p = random_arm(n, spatial, &rng);
    std::vector<double> q, qd;
    random_state(n, &rng, &q, &qd);
    const Reference ref = kdl_terms(p, q, qd);
    std::vector<double> bias_ref(n), mass_flat;
    for (int i = 0; i < n; ++i) {
      bias_ref[i] = ref.coriolis[i] + ref.gravity[i];
      for (int k = 0; k < n; ++k) mass_flat.push_back(ref.mass[i][k]);
    }
    const double mscale = max_abs(mass_flat), bscale = std::max(max_abs(bias_ref), 1e-12);
    ArmTerms t;
    arm_terms(p, q.data(), qd.data(), nullptr, ArmRotors::kNone, &t);
    double plan_mass[kMaxJoints][kMaxJoints], plan_bias[kMaxJoints];
    const bool parallel = all_axes_parallel(p);
    if (parallel) chain_terms(p, q.data(), qd.data(), plan_mass, plan_bias);
    for (int i = 0; i < n; ++i) {
      worst.add(&worst.bias, std::fabs(t.bias[i] - bias_ref[i]) / bscale);
      if (parallel) planar.add(&planar.bias, std::fabs(plan_bias[i] - bias_ref[i]) / bscale);
      for (int k = 0; k < n; ++k) {
        worst.add(&worst.mass, std::fabs(t.mass[i][k] - ref.mass[i][k]) / mscale);
        if (parallel) {
          planar.add(&planar.mass, std::fabs(plan_mass[i][k] - ref.mass[i][k]) / mscale);
        }
      }
    }
  }
  std::printf(
      "%s, %d random arms (n 1..7) and states against KDL: worst relative error "
      "mass %.2e, bias %.2e (arm_terms)",
      what, kStates, worst.mass, worst.bias);
  if (!spatial) std::printf("; mass %.2e, bias %.2e (chain_terms)", planar.mass, planar.bias);
  std::printf("\n");
  EXPECT_LT(worst.mass, tol);
  EXPECT_LT(worst.bias, tol);
  if (!spatial) {
    EXPECT_LT(planar.mass, tol);
    EXPECT_LT(planar.bias, tol);
  }
}

// Both in double precision with O(n^2) operations on values of order 1:
// agreement to 1e-12 of the largest entry (measured: see the printed line).
constexpr double kTol = 1e-12;

TEST(KdlReference, PlanarArmsLinkTermsMatchKdl) { compare_links(false, kTol, "planar"); }

TEST(KdlReference, SpatialArmsLinkTermsMatchKdl) { compare_links(true, kTol, "spatial"); }

// ---- The rotors: Lagrange's equations of their energy ------------------------

// The joint axes z_1..z_n in base coordinates at q, from KDL's forward
// kinematics: z_1 is the base's z, z_i the z of segment i-1's tip frame.
std::vector<KDL::Vector> joint_axes(const KDL::Chain& chain, const std::vector<double>& q) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  const unsigned n = chain.getNrOfJoints();
  KDL::JntArray jq(n);
  for (unsigned i = 0; i < n; ++i) jq(i) = q[i];
  std::vector<KDL::Vector> z(n);
  z[0] = KDL::Vector(0.0, 0.0, 1.0);
  for (unsigned i = 1; i < n; ++i) {
    KDL::Frame f;
    EXPECT_GE(fk.JntToCart(jq, f, static_cast<int>(i)), 0);
    z[i] = f.M.UnitZ();
  }
  return z;
}

// The kinetic energy of links and rotors in [q; theta] coordinates: links
// 1/2 qd' M_L(q) qd (KDL's mass matrix), rotor i 1/2 Im_i s_i^2 with
// s_i = gamma_i thetad_i + z_i' omega_{i-1}, omega_{i-1} = sum_{j<i} z_j qd_j.
double kinetic(const PlantParams& p, const std::vector<double>& q, const std::vector<double>& qd,
               const std::vector<double>& thetad) {
  const KDL::Chain chain = kdl_chain(p);
  const Reference ref = kdl_terms(p, q, qd);
  const std::vector<KDL::Vector> z = joint_axes(chain, q);
  double t = 0.0;
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.n; ++k) t += 0.5 * qd[i] * ref.mass[i][k] * qd[k];
  }
  KDL::Vector omega = KDL::Vector::Zero();
  for (int i = 0; i < p.n; ++i) {
    const double s = p.joints[i].gear_ratio * thetad[i] + KDL::dot(z[i], omega);
    t += 0.5 * p.joints[i].rotor_inertia_kgm2 * s * s;
    omega = omega + z[i] * qd[i];
  }
  return t;
}

// The generalized momentum dT/d(velocities) at q: T is quadratic in the
// velocities, so a central difference of any step is exact (step 1).
std::vector<double> momentum(const PlantParams& p, const std::vector<double>& q,
                             const std::vector<double>& v) {  // v = [qd; thetad]
  const int n = p.n;
  std::vector<double> out(2 * n);
  auto t_at = [&](const std::vector<double>& w) {
    return kinetic(p, q, std::vector<double>(w.begin(), w.begin() + n),
                   std::vector<double>(w.begin() + n, w.end()));
  };
  for (int k = 0; k < 2 * n; ++k) {
    std::vector<double> a = v, b = v;
    a[k] += 1.0;
    b[k] -= 1.0;
    out[k] = 0.5 * (t_at(a) - t_at(b));
  }
  return out;
}

// Lagrange's equations at zero accelerations, by central differences in q
// (step h: error O(h^2) against rounding O(eps / h)). q_rows: d/dt(dT/dqd) -
// dT/dq + G; theta_rows: d/dt(dT/dthetad) (T has no theta). d/dt of the
// momentum is its directional derivative along qd.
struct Lagrange {
  std::vector<double> q_rows, theta_rows;
};
Lagrange lagrange(const PlantParams& p, const std::vector<double>& q, const std::vector<double>& qd,
                  const std::vector<double>& thetad) {
  const int n = p.n;
  const double h = 1e-5;
  std::vector<double> v(qd);
  v.insert(v.end(), thetad.begin(), thetad.end());
  std::vector<double> qa = q, qb = q;
  for (int i = 0; i < n; ++i) {
    qa[i] += h * qd[i];
    qb[i] -= h * qd[i];
  }
  const std::vector<double> pa = momentum(p, qa, v), pb = momentum(p, qb, v);
  const std::vector<double> g = kdl_terms(p, q, qd).gravity;
  Lagrange out{std::vector<double>(n), std::vector<double>(n)};
  for (int k = 0; k < n; ++k) {
    std::vector<double> a = q, b = q;
    a[k] += h;
    b[k] -= h;
    const double dtdq = (kinetic(p, a, qd, thetad) - kinetic(p, b, qd, thetad)) / (2 * h);
    out.q_rows[k] = (pa[k] - pb[k]) / (2 * h) - dtdq + g[k];
    out.theta_rows[k] = (pa[k + n] - pb[k + n]) / (2 * h);
  }
  return out;
}

// kRigid (theta = q) and kSpring (theta free). The mass: the Hessian of T in
// [qd; thetad] (exact, from the momentum), kRigid's the sum of its four
// n x n blocks, kSpring's the [q, q] block, and the coupling [theta_i, q_k]
// = Im_i gamma_i z_i' z_k (axis_dot). The bias: the Lagrangian's q rows,
// plus for kRigid the theta rows (theta = q); kSpring's theta rows are
// Im_i gamma_i spin_accel_i.
TEST(RotorTerms, RigidAndSpringRotorsFollowTheirLagrangian) {
  std::mt19937 rng(0x207012);
  double worst_mass = 0.0, worst_bias = 0.0, worst_coupling = 0.0, worst_spin = 0.0;
  const int cases = 60;
  for (int s = 0; s < cases; ++s) {
    const int n = 2 + s % 5;
    const PlantParams p = random_arm(n, /*spatial=*/s % 3 != 0, &rng);
    std::vector<double> q, qd, thetad;
    random_state(n, &rng, &q, &qd);
    random_state(n, &rng, &thetad, &thetad);       // any velocities
    std::vector<std::vector<double>> hess(2 * n);  // column k: d momentum / d v_k
    for (int k = 0; k < 2 * n; ++k) {
      std::vector<double> e(2 * n, 0.0);
      e[k] = 1.0;
      hess[k] = momentum(p, q, e);
    }
    double mscale = 0.0;
    for (const auto& col : hess) mscale = std::max(mscale, max_abs(col));
    for (ArmRotors kind : {ArmRotors::kRigid, ArmRotors::kSpring}) {
      const bool spring = kind == ArmRotors::kSpring;
      ArmTerms t;
      arm_terms(p, q.data(), qd.data(), spring ? thetad.data() : nullptr, kind, &t);
      const Lagrange l = lagrange(p, q, qd, spring ? thetad : qd);
      std::vector<double> bias = l.q_rows;
      if (!spring) {
        for (int i = 0; i < n; ++i) bias[i] += l.theta_rows[i];
      }
      const double bscale = std::max(max_abs(bias), 1e-12);
      for (int i = 0; i < n; ++i) {
        for (int k = 0; k < n; ++k) {
          const double want =
              spring ? hess[k][i]
                     : hess[k][i] + hess[k + n][i] + hess[k][i + n] + hess[k + n][i + n];
          worst_mass = std::max(worst_mass, std::fabs(t.mass[i][k] - want) / mscale);
          if (spring && k < i) {
            const double model =
                p.joints[i].rotor_inertia_kgm2 * p.joints[i].gear_ratio * t.axis_dot[i][k];
            worst_coupling = std::max(worst_coupling, std::fabs(model - hess[k][i + n]) / mscale);
          }
        }
        worst_bias = std::max(worst_bias, std::fabs(t.bias[i] - bias[i]) / bscale);
        if (spring) {
          const double model =
              p.joints[i].rotor_inertia_kgm2 * p.joints[i].gear_ratio * t.spin_accel[i];
          worst_spin = std::max(worst_spin, std::fabs(model - l.theta_rows[i]) / bscale);
        }
      }
    }
  }
  std::printf(
      "rotors, %d random arms (n 2..6, 2 of 3 spatial) and states, kRigid and kSpring, "
      "against the Lagrangian: worst relative error mass %.2e, bias %.2e, "
      "[theta, q] coupling %.2e, theta bias %.2e\n",
      cases, worst_mass, worst_bias, worst_coupling, worst_spin);
  // The mass from exact differences of a quadratic: rounding only. The
  // biases from central differences in q at h = 1e-5: O(h^2) ~ 1e-10 of the
  // terms' third derivatives, against rounding ~1e-16 / 1e-5 = 1e-11.
  EXPECT_LT(worst_mass, 1e-11);
  EXPECT_LT(worst_coupling, 1e-11);
  EXPECT_LT(worst_bias, 1e-7);
  EXPECT_LT(worst_spin, 1e-7);
}

}  // namespace
}  // namespace mrm::sim
