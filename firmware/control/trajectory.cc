// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/trajectory.h"

#include "firmware/control/elementary.h"

namespace mrm::control {

bool SineTrajectory::set(const SineTerm* terms, int n, double scale) noexcept {
  if (n < 0 || n > kMaxTerms) return false;
  for (int i = 0; i < n; ++i) {
    terms_[i] = terms[i];
    terms_[i].amplitude_rad *= scale;
  }
  n_ = n;
  return true;
}

JointReference SineTrajectory::evaluate(double t) const noexcept {
  JointReference r;
  for (int i = 0; i < n_; ++i) {
    const SineTerm& k = terms_[i];
    const double arg = k.omega_rad_s * t + k.phase_rad;
    double s, c;
    elementary::sincos(arg, &s, &c);
    r.q += k.amplitude_rad * s;
    r.qd += k.amplitude_rad * k.omega_rad_s * c;
    r.qdd -= k.amplitude_rad * k.omega_rad_s * k.omega_rad_s * s;
  }
  return r;
}

}  // namespace mrm::control
