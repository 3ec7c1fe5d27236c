// SPDX-License-Identifier: Apache-2.0
// The firmware's parameter check (firmware/control/joint_params_check.h): the
// one the joint module's configuration must pass, on the host (the config
// loader adds the family margins) and on the MCU.
#include "firmware/control/joint_params_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace mrm::control {
namespace {

TEST(ParamCheck, DefaultsPass) { EXPECT_TRUE(check_joint_control(JointControlParams{}).ok()); }

TEST(ParamCheck, RangeNamesTheParameter) {
  JointControlParams p;
  p.gear_ratio = 0.5;
  const ParamCheck c = check_joint_control(p);
  EXPECT_EQ(c.rule, ParamRule::kRange);
  EXPECT_STREQ(c.what, "gear_ratio");
  EXPECT_EQ(c.value, 0.5);
  EXPECT_EQ(c.min, 1.0);
  p = JointControlParams{};
  p.beta = NAN;
  EXPECT_EQ(check_joint_control(p).rule, ParamRule::kRange);
}

TEST(ParamCheck, CrossParameterRules) {
  JointControlParams p;
  p.tsm_q = 2.0;  // q/p = 0.4
  EXPECT_EQ(check_joint_control(p).rule, ParamRule::kTsmExponent);
  p = JointControlParams{};
  p.eso_omega0_rad_s = 1000.0;  // w0 h = 1
  EXPECT_EQ(check_joint_control(p).rule, ParamRule::kEsoBandwidth);
  p = JointControlParams{};
  p.eps_f_rad_s = 1e-5;  // b0 h rho_f / eps_f = 0.83 * 3e-3 / 1e-5
  const ParamCheck c = check_joint_control(p);
  EXPECT_EQ(c.rule, ParamRule::kBoundaryLayer);
  EXPECT_GT(c.value, 0.5);
  EXPECT_NE(std::strstr(c.requirement, "0.5"), nullptr);
}

}  // namespace
}  // namespace mrm::control
