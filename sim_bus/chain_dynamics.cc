// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/chain_dynamics.h"

#include <cmath>

#include "sim_bus/cholesky.h"
#include "sim_bus/plant.h"

namespace mrm::sim {

namespace {

struct V3 {
  double x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// A slender rod along x: inertia I about both transverse axes through its
// centre of mass, 0 about its own axis.
inline V3 rod_inertia_times(double inertia, const V3& x, const V3& v) {
  return inertia * (v + (-dot(x, v)) * x);
}

// A symmetric 3x3 matrix (rotational inertia about the world origin).
struct Sym3 {
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;
  void add_outer(double s, const V3& a) {  // += s a a'
    xx += s * a.x * a.x;
    xy += s * a.x * a.y;
    xz += s * a.x * a.z;
    yy += s * a.y * a.y;
    yz += s * a.y * a.z;
    zz += s * a.z * a.z;
  }
  void add_diagonal(double s) {
    xx += s;
    yy += s;
    zz += s;
  }
  V3 times(const V3& v) const {
    return {xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z,
            xz * v.x + yz * v.y + zz * v.z};
  }
};

}  // namespace

bool all_axes_parallel(const PlantParams& p) noexcept {
  for (int i = 1; i < p.n; ++i) {
    if (p.joints[i].axis != JointAxis::kParallel) return false;
  }
  return true;
}

// World coordinates (gravity -y, joint 1 about z). Link i's frame (x_i along
// the link, z_i its joint axis, y_i = z_i x x_i) is link i-1's, turned by the
// axis option (plant_params.h), then by q_i about z_i. Link i spans p_i to
// p_{i+1} = p_i + l_i x_i, its centre of mass at p_i + lc_i x_i.
void arm_terms(const PlantParams& p, const double* q, const double* qd, const double* thetad,
               ArmRotors rotors, ArmTerms* out) noexcept {
  const int n = p.n;
  const bool with_rotors = rotors != ArmRotors::kNone;
  const double* rate = rotors == ArmRotors::kSpring ? thetad : qd;
  V3 ux[kMaxJoints], uz[kMaxJoints], pos[kMaxJoints];  // x_i, z_i, p_i
  V3 omega[kMaxJoints], beta[kMaxJoints];  // angular velocity; angular acceleration at qdd = 0
  V3 acc[kMaxJoints];  // COM acceleration at qdd = 0, gravity as an upward base acceleration
  V3 rotor_moment[kMaxJoints];  // moment rotor i needs from link i-1 (at qdd = thetadd = 0)

  // Forward: kinematics, velocities, accelerations at qdd = 0.
  V3 x{1.0, 0.0, 0.0}, y{0.0, 1.0, 0.0}, z{0.0, 0.0, 1.0}, o{0.0, 0.0, 0.0};
  V3 w{0.0, 0.0, 0.0}, b{0.0, 0.0, 0.0}, a{0.0, p.gravity_m_s2, 0.0};  // of link i-1, point p_i
  for (int i = 0; i < n; ++i) {
    const JointPlantParams& j = p.joints[i];
    if (i > 0 && j.axis == JointAxis::kPerpendicular) {  // -90 degrees about x
      const V3 y_prev = y;
      y = -1.0 * z;
      z = y_prev;
    }
    // Rotor i on link i-1 (w, b are link i-1's), spinning about z = z_i:
    // its angular momentum Im s_i z_i changes at Im (ds_i/dt z_i + s_i w x z_i).
    out->spin_accel[i] = dot(z, b);
    for (int k = 0; k < n; ++k) out->axis_dot[i][k] = k < i ? dot(z, uz[k]) : 0.0;
    if (with_rotors) {
      const double spin = j.gear_ratio * rate[i] + dot(z, w);
      rotor_moment[i] = j.rotor_inertia_kgm2 * (out->spin_accel[i] * z + spin * cross(w, z));
    }
    double s, c;
    plant_math::sincos(q[i], &s, &c);
    const V3 xr = c * x + s * y;
    y = c * y + (-s) * x;
    x = xr;
    ux[i] = x;
    uz[i] = z;
    pos[i] = o;
    const V3 w_prev = w;
    w = w + qd[i] * z;
    b = b + qd[i] * cross(w_prev, z);
    omega[i] = w;
    beta[i] = b;
    const V3 d = j.link_com_m * x, r = j.link_length_m * x;
    acc[i] = a + cross(b, d) + cross(w, cross(w, d));
    a = a + cross(b, r) + cross(w, cross(w, r));
    o = o + r;
  }

  // Backward: Newton-Euler for the bias, composite inertias (about the world
  // origin) for the mass matrix, M_ik = S_k' I^c_i S_i (k <= i) with the
  // joint's motion S = [z; p x z].
  V3 f{0.0, 0.0, 0.0}, mom{0.0, 0.0, 0.0};  // force, moment about p_{i+1}, of all beyond link i
  double mc = 0.0;
  V3 h{0.0, 0.0, 0.0};  // composite mass, first moment about the origin
  Sym3 jo;              // composite rotational inertia about the origin
  V3 lin[kMaxJoints];
  for (int k = 0; k < n; ++k) lin[k] = cross(pos[k], uz[k]);
  for (int i = n - 1; i >= 0; --i) {
    const JointPlantParams& j = p.joints[i];
    const V3 d = j.link_com_m * ux[i], r = j.link_length_m * ux[i];
    mom = mom + cross(r, f);  // now about p_i
    const V3 fc = j.link_mass_kg * acc[i];
    f = f + fc;
    mom = mom + cross(d, fc) + rod_inertia_times(j.link_inertia_kgm2, ux[i], beta[i]) +
          cross(omega[i], rod_inertia_times(j.link_inertia_kgm2, ux[i], omega[i]));
    const V3 c = pos[i] + d;
    mc += j.link_mass_kg;
    h = h + j.link_mass_kg * c;
    jo.add_diagonal(j.link_inertia_kgm2 + j.link_mass_kg * dot(c, c));
    jo.add_outer(-j.link_inertia_kgm2, ux[i]);
    jo.add_outer(-j.link_mass_kg, c);
    if (with_rotors && i + 1 < n) {
      mom = mom + rotor_moment[i + 1];
      jo.add_outer(p.joints[i + 1].rotor_inertia_kgm2, uz[i + 1]);
    }
    out->bias[i] = dot(uz[i], mom);
    // The composite's momentum under the unit motion of joint i.
    const V3 ang = jo.times(uz[i]) + cross(h, lin[i]);
    const V3 lm = mc * lin[i] + cross(uz[i], h);
    for (int k = 0; k <= i; ++k) {
      const double m = dot(uz[k], ang) + dot(lin[k], lm);
      out->mass[i][k] = m;
      out->mass[k][i] = m;
    }
  }
  if (rotors == ArmRotors::kRigid) {  // the rotor's own joint: a_i = gamma_i e_i + b_i
    for (int i = 0; i < n; ++i) {
      const JointPlantParams& j = p.joints[i];
      const double ig = j.rotor_inertia_kgm2 * j.gear_ratio;
      out->bias[i] += ig * out->spin_accel[i];
      out->mass[i][i] += ig * j.gear_ratio;
      for (int k = 0; k < i; ++k) {
        out->mass[i][k] += ig * out->axis_dot[i][k];
        out->mass[k][i] = out->mass[i][k];
      }
    }
  }
}

// M_il = sum_{k >= max(i, l)} m_k Jv_k,i . Jv_k,l + I_k with Jv_k,i = z x (c_k - p_i);
// in the plane (z x a) . (z x b) = a . b. For l <= i,
//   (c_k - p_i) . (c_k - p_l) = |c_k - p_i|^2 + (c_k - p_i) . (p_i - p_l),
// so row i needs only the sums over the links beyond joint i
//   A_i = sum m_k |c_k - p_i|^2 + I_k,  B_i = sum m_k (c_k - p_i)
// (M_ii = A_i, M_il = A_i + B_i . (p_i - p_l)): O(n^2) in all, against the
// O(n^3) of summing every link's Jacobian product; relative coordinates keep
// the sums as well conditioned as the products were. The bias is the same
// Jacobian against each COM's acceleration at qdd = 0 plus gravity.
namespace {

// N > 0: the chain's length known at compile time, so the loops unroll; the
// same operations in the same order as N = 0 (the same bits). kLower: the
// lower triangle only, each entry plus add's (chain_terms_lower).
template <int N, bool kLower>
void chain_terms_n(const PlantParams& p, const double* q, const double* qd,
                   const double (*add)[2 * kMaxJoints], double (*mass)[kMaxJoints],
                   double* bias) noexcept {
  const int n = N > 0 ? N : p.n;
  double px[kMaxJoints], py[kMaxJoints];  // joint positions
  double cx[kMaxJoints], cy[kMaxJoints];  // centres of mass
  double ax[kMaxJoints], ay[kMaxJoints];  // COM acceleration at qdd = 0, gravity added
  double phi = 0.0, omega = 0.0, x = 0.0, y = 0.0, bx = 0.0, by = p.gravity_m_s2;
  for (int i = 0; i < n; ++i) {
    const JointPlantParams& j = p.joints[i];
    phi += q[i];
    omega += qd[i];
    const double ux = std::cos(phi), uy = std::sin(phi);
    px[i] = x;
    py[i] = y;
    cx[i] = x + j.link_com_m * ux;
    cy[i] = y + j.link_com_m * uy;
    // Centripetal acceleration of the COM: -sum of l Omega^2 u over the chain.
    const double w2 = omega * omega;
    ax[i] = bx - j.link_com_m * w2 * ux;
    ay[i] = by - j.link_com_m * w2 * uy;
    bx -= j.link_length_m * w2 * ux;
    by -= j.link_length_m * w2 * uy;
    x += j.link_length_m * ux;
    y += j.link_length_m * uy;
  }
  for (int i = 0; i < n; ++i) {
    double a = 0.0, sx = 0.0, sy = 0.0, b = 0.0;
    for (int k = i; k < n; ++k) {
      const JointPlantParams& j = p.joints[k];
      const double dx = cx[k] - px[i], dy = cy[k] - py[i];
      a += j.link_mass_kg * (dx * dx + dy * dy) + j.link_inertia_kgm2;
      sx += j.link_mass_kg * dx;
      sy += j.link_mass_kg * dy;
      b += j.link_mass_kg * (dx * ay[k] - dy * ax[k]);
    }
    bias[i] = b;
    mass[i][i] = kLower ? a + add[i][i] : a;
    for (int l = 0; l < i; ++l) {
      const double m = a + sx * (px[i] - px[l]) + sy * (py[i] - py[l]);
      if (kLower) {
        mass[i][l] = m + add[i][l];
      } else {
        mass[i][l] = m;
        mass[l][i] = m;
      }
    }
  }
}

}  // namespace

void chain_terms(const PlantParams& p, const double* q, const double* qd,
                 double (*mass)[kMaxJoints], double* bias) noexcept {
  cholesky::with_order(p.n, [&](auto order) {
    chain_terms_n<decltype(order)::value, false>(p, q, qd, nullptr, mass, bias);
  });
}

void chain_terms_lower(const PlantParams& p, const double* q, const double* qd,
                       const double (*add)[2 * kMaxJoints], double (*mass)[kMaxJoints],
                       double* bias) noexcept {
  cholesky::with_order(p.n, [&](auto order) {
    chain_terms_n<decltype(order)::value, true>(p, q, qd, add, mass, bias);
  });
}

void chain_terms(const PlantParams& p, const VecN& q, const VecN& qd, ChainTerms* out) noexcept {
  const int n = p.n;
  ArmTerms t;
  if (all_axes_parallel(p)) {
    chain_terms(p, q.data(), qd.data(), t.mass, t.bias);
  } else {
    arm_terms(p, q.data(), qd.data(), nullptr, ArmRotors::kNone, &t);
  }
  out->mass.resize(n, n);
  out->bias.resize(n);
  for (int i = 0; i < n; ++i) {
    out->bias[i] = t.bias[i];
    for (int l = 0; l < n; ++l) out->mass(i, l) = t.mass[i][l];
  }
}

}  // namespace mrm::sim
