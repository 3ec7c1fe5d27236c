// SPDX-License-Identifier: Apache-2.0
// Desired joint trajectories of the paper's section IV: sums of sines.
// Erratum: "(3/10) sin(pi/20) t" means 0.3 sin(pi t / 20).
// HARD-REAL-TIME (evaluate): closed-form, no state.
#pragma once

#include "firmware/control/joint_controller.h"

namespace mrm::control {

struct SineTerm {
  double amplitude_rad = 0.0;
  double omega_rad_s = 0.0;
  double phase_rad = 0.0;
};

class SineTrajectory {
 public:
  static constexpr int kMaxTerms = 4;
  // Returns false (and keeps nothing) when more than kMaxTerms are given.
  bool set(const SineTerm* terms, int n, double scale) noexcept;
  JointReference evaluate(double t) const noexcept;
  int size() const noexcept { return n_; }
  const SineTerm& term(int i) const noexcept { return terms_[i]; }

 private:
  SineTerm terms_[kMaxTerms];
  int n_ = 0;
};

}  // namespace mrm::control
