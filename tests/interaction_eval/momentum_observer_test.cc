// SPDX-License-Identifier: Apache-2.0
// The momentum observer on a rotor that is exactly the module's declared
// model: the residual follows an unmodelled torque with its first-order lag
// and stays near zero without one, whatever the motion.
#include <gtest/gtest.h>

#include <cmath>

#include "interaction_eval/momentum_observer.h"

namespace mrm::eval {
namespace {

TEST(MomentumObserver, ResidualFollowsTheUnmodelledTorque) {
  control::JointControlParams m;
  m.bf_hat_nms_per_rad = m.fc_hat_nm = m.fs_hat_nm = 0.0;  // a frictionless rotor, declared so
  const double h = m.period_s, j = m.rotor_inertia_kgm2 * m.gear_ratio, gamma = m.gear_ratio;
  MomentumObserverParams p;
  p.gain_per_s = 100.0;
  MomentumObserver obs(m, p);
  // J qdd = tau - tau_s / gamma - d, integrated finely between the samples.
  double q = 0.0, v = 0.0, max_quiet = 0.0, r_at_2s = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * h;
    const double tau = 0.05 * std::sin(2.0 * M_PI * 0.7 * t), tau_s = 2.0 * std::cos(t);
    obs.step(q, tau_s, tau);
    const double d = t >= 1.5 ? 0.02 : 0.0;
    for (int s = 0; s < 100; ++s) {
      const double a = (tau - tau_s / gamma - d) / j;
      q += v * h / 100 + 0.5 * a * (h / 100) * (h / 100);
      v += a * h / 100;
    }
    if (t > 0.1 && t < 1.5) max_quiet = std::max(max_quiet, std::fabs(obs.residual()));
    if (k == 2000) r_at_2s = obs.residual();
  }
  EXPECT_LT(max_quiet, 1e-3);                // against a torque of 0.02 Nm
  EXPECT_NEAR(r_at_2s, -0.02, 0.02 * 0.02);  // 0.5 s = 50 time constants: settled
}

}  // namespace
}  // namespace mrm::eval
