#include "sim_bus/chain_dynamics.h"

#include <cmath>

namespace mrm::sim {

void chain_terms(const PlantParams& p, const double* q, const double* qd,
                 double (*mass)[kMaxJoints], double* bias) noexcept {
  const int n = p.n;
  double ux[kMaxJoints], uy[kMaxJoints];  // link directions
  double px[kMaxJoints], py[kMaxJoints];  // joint positions
  double cx[kMaxJoints], cy[kMaxJoints];  // centres of mass
  double ax[kMaxJoints], ay[kMaxJoints];  // COM acceleration at qdd = 0 (velocity products)
  double phi = 0.0, omega = 0.0, x = 0.0, y = 0.0, bx = 0.0, by = 0.0;
  for (int i = 0; i < n; ++i) {
    const JointPlantParams& j = p.joints[i];
    phi += q[i];
    omega += qd[i];
    ux[i] = std::cos(phi);
    uy[i] = std::sin(phi);
    px[i] = x;
    py[i] = y;
    cx[i] = x + j.link_com_m * ux[i];
    cy[i] = y + j.link_com_m * uy[i];
    // Centripetal acceleration of the COM: -sum of l Omega^2 u over the chain.
    const double w2 = omega * omega;
    ax[i] = bx - j.link_com_m * w2 * ux[i];
    ay[i] = by - j.link_com_m * w2 * uy[i];
    bx -= j.link_length_m * w2 * ux[i];
    by -= j.link_length_m * w2 * uy[i];
    x += j.link_length_m * ux[i];
    y += j.link_length_m * uy[i];
  }
  for (int i = 0; i < n; ++i) {
    bias[i] = 0.0;
    for (int l = 0; l < n; ++l) mass[i][l] = 0.0;
  }
  // Jv_k column i = z x (c_k - p_i) for i <= k.
  for (int k = 0; k < n; ++k) {
    const JointPlantParams& j = p.joints[k];
    double jx[kMaxJoints], jy[kMaxJoints];
    for (int i = 0; i <= k; ++i) {
      jx[i] = -(cy[k] - py[i]);
      jy[i] = cx[k] - px[i];
    }
    for (int i = 0; i <= k; ++i) {
      for (int l = 0; l <= i; ++l) {
        const double m = j.link_mass_kg * (jx[i] * jx[l] + jy[i] * jy[l]) + j.link_inertia_kgm2;
        mass[i][l] += m;
        if (l != i) mass[l][i] += m;
      }
      bias[i] += j.link_mass_kg * (jx[i] * ax[k] + jy[i] * (ay[k] + p.gravity_m_s2));
    }
  }
}

void chain_terms(const PlantParams& p, const VecN& q, const VecN& qd, ChainTerms* out) noexcept {
  const int n = p.n;
  double mass[kMaxJoints][kMaxJoints], bias[kMaxJoints];
  chain_terms(p, q.data(), qd.data(), mass, bias);
  out->mass.resize(n, n);
  out->bias.resize(n);
  for (int i = 0; i < n; ++i) {
    out->bias[i] = bias[i];
    for (int l = 0; l < n; ++l) out->mass(i, l) = mass[i][l];
  }
}

}  // namespace mrm::sim
