// SPDX-License-Identifier: Apache-2.0
// The identification mode on a joint much heavier than its gains assume
// (they see 2 Im gamma): a link ten times that, pulled off its posture by
// gravity (an inverted pendulum, 0.2 Nm motor side). The whole excitation runs
// without crossing the user's velocity or position limit: past 0.9 of the
// velocity limit the mode brakes with the whole torque. (Without the brake
// the same run latches the velocity fault in the fastest sweep, at 2.01
// rad/s: the lagging PID overshoots once it catches up.)
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/module/identification_mode.h"

namespace mrm::module {
namespace {

struct HeavyRun {
  double worst_v = 0.0, worst_q = 0.0;
  bool braked = false;
  FaultCode fault = FaultCode::kNone;
};

HeavyRun run_heavy(double ratio, double gravity_nm) {
  IdentificationParams p;
  control::JointControlParams c;
  IdentificationMode mode;
  mode.configure(p, c, 0, 1);
  const double h = c.period_s;
  const double j = ratio * 2.0 * c.rotor_inertia_kgm2 * c.gear_ratio;  // link coordinates
  double q = 0.0, v = 0.0;
  mode.start(q);
  HeavyRun r;
  for (double t = 0.0; t < mode.duration_s(); t += h) {
    const double q_read = std::round(q / 7.7e-6) * 7.7e-6;
    const IdentificationOutput out = mode.hrt_step(q_read);
    if (out.fault != FaultCode::kNone) {
      r.fault = out.fault;
      break;
    }
    r.braked = r.braked || (out.saturated && std::fabs(v) > 0.85 * p.velocity_max_rad_s);
    const double a = (out.tau_nm + gravity_nm * std::sin(q) - 0.01 * v) / j;
    q += h * v + 0.5 * h * h * a;
    v += h * a;
    r.worst_v = std::fmax(r.worst_v, std::fabs(v));
    r.worst_q = std::fmax(r.worst_q, std::fabs(q));
  }
  return r;
}

TEST(IdentificationLimits, AHeavyFallingJointStaysInsideTheUsersLimits) {
  const IdentificationParams p;
  const HeavyRun r = run_heavy(10.0, 0.2);
  EXPECT_EQ(r.fault, FaultCode::kNone);
  EXPECT_TRUE(r.braked) << "the case must reach the velocity bound to test it";
  EXPECT_LE(r.worst_v, p.velocity_max_rad_s);
  EXPECT_LE(r.worst_q, p.span_rad);
}

TEST(IdentificationLimits, ALightJointNeverBrakes) {
  const HeavyRun r = run_heavy(1.0, 0.0);
  EXPECT_EQ(r.fault, FaultCode::kNone);
  EXPECT_FALSE(r.braked);
}

}  // namespace
}  // namespace mrm::module
