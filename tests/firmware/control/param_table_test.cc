// SPDX-License-Identifier: Apache-2.0
// joint_params.h: the declaration table of every controller parameter.
#include "firmware/control/joint_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>

namespace mrm::control {
namespace {

TEST(ParamTable, EveryDefaultWithinRangeNamesUniqueUnitsNonEmpty) {
  size_t n = 0;
  const ParamInfo<JointControlParams>* table = joint_control_param_table(&n);
  ASSERT_NE(table, nullptr);
  ASSERT_GT(n, 20u);
  const JointControlParams defaults;
  std::set<std::string> names;
  for (size_t i = 0; i < n; ++i) {
    const ParamInfo<JointControlParams>& p = table[i];
    ASSERT_NE(p.name, nullptr);
    ASSERT_NE(p.unit, nullptr);
    ASSERT_NE(p.doc, nullptr);
    EXPECT_GT(std::strlen(p.name), 0u);
    EXPECT_GT(std::strlen(p.unit), 0u) << p.name;
    EXPECT_GT(std::strlen(p.doc), 0u) << p.name;
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate " << p.name;
    EXPECT_LE(p.min, p.max) << p.name;
    const double def = p.get(defaults);
    EXPECT_TRUE(std::isfinite(def)) << p.name;
    EXPECT_GE(def, p.min) << p.name;
    EXPECT_LE(def, p.max) << p.name;
  }
  // Every member is reached by exactly one row (one double per row; an enum
  // setting between doubles takes one double's room with its padding).
  EXPECT_EQ(n * sizeof(double), sizeof(JointControlParams));
}

TEST(ParamTable, MembersPointAtTheirOwnField) {
  size_t n = 0;
  const ParamInfo<JointControlParams>* table = joint_control_param_table(&n);
  JointControlParams p;
  auto value_of_row = [&](size_t i) {
    const ParamChoices& c = table[i].choices;
    return c.names ? static_cast<double>(i % c.count) : static_cast<double>(i) + 0.5;
  };
  for (size_t i = 0; i < n; ++i) table[i].set(p, value_of_row(i));
  std::set<double> seen;
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(table[i].get(p), value_of_row(i)) << table[i].name;
    if (!table[i].choices.names) seen.insert(table[i].get(p));
  }
  size_t numbers = 0;
  for (size_t i = 0; i < n; ++i) numbers += table[i].choices.names ? 0 : 1;
  EXPECT_EQ(seen.size(), numbers);
  // Spot checks of names against fields.
  for (size_t i = 0; i < n; ++i) {
    if (std::strcmp(table[i].name, "period_s") == 0) {
      EXPECT_EQ(table[i].get, &get_param<&JointControlParams::period_s>);
    }
    if (std::strcmp(table[i].name, "tau_max_nm") == 0) {
      EXPECT_EQ(table[i].get, &get_param<&JointControlParams::tau_max_nm>);
      EXPECT_STREQ(table[i].unit, "Nm");
    }
  }
}

// An enum setting is a choice by name; out-of-range indices (NaN included)
// become an invalid value that the declared range refuses.
TEST(ParamTable, EnumSettingsAreChoicesByName) {
  size_t n = 0;
  const ParamInfo<JointControlParams>* table = joint_control_param_table(&n);
  const ParamInfo<JointControlParams>* vs = nullptr;
  for (size_t i = 0; i < n; ++i)
    if (std::strcmp(table[i].name, "velocity_source") == 0) vs = &table[i];
  ASSERT_NE(vs, nullptr);
  ASSERT_EQ(vs->choices.count, 2u);
  EXPECT_STREQ(vs->choices.names[0], "filtered_difference");
  EXPECT_STREQ(vs->choices.names[1], "eso_x2");
  EXPECT_EQ(vs->min, 0.0);
  EXPECT_EQ(vs->max, 1.0);
  JointControlParams p;
  EXPECT_EQ(p.velocity_source, VelocitySource::kFilteredDifference);
  vs->set(p, 1.0);
  EXPECT_EQ(p.velocity_source, VelocitySource::kEsoX2);
  EXPECT_STREQ(to_string(p.velocity_source), "eso_x2");
  for (double bad : {-1.0, 1e9, std::nan("")}) {
    vs->set(p, bad);
    EXPECT_GT(vs->get(p), vs->max) << bad;
    EXPECT_STREQ(to_string(p.velocity_source), "unknown");
  }
}

// The starting values of the law (docs/control-law.md), with the observer
// bandwidth this project chose by the loop analysis (docs/loop-analysis.md).
TEST(ParamTable, DefaultsAreTheLawsStartingValues) {
  const JointControlParams p;
  EXPECT_EQ(p.period_s, 1e-3);
  EXPECT_EQ(p.gear_ratio, 100.0);
  EXPECT_EQ(p.rotor_inertia_kgm2, 1.2e-5);
  EXPECT_DOUBLE_EQ(p.tsm_q / p.tsm_p, 0.6);
  EXPECT_EQ(p.eso_omega0_rad_s, 400.0);
  EXPECT_LT(p.eso_omega0_rad_s * p.period_s, 1.0);  // forward-Euler observer poles at 1 - w0 h
  EXPECT_EQ(p.torque_fb_direct_share, 0.7);
  EXPECT_EQ(p.torque_fb_lowpass_hz, 1.5);
  EXPECT_EQ(p.tau_max_nm, 0.5);
  // Discrete boundary-layer stability (docs/control-law.md, step 5) for the rho_f term and the
  // sigma regressor entry alone (|Y_1| = 1): b0 h (rho_f/eps_f + rho_n/eps_n) <= 0.5.
  const double b0 = 1.0 / (p.rotor_inertia_kgm2 * p.gear_ratio);
  EXPECT_LE(b0 * p.period_s * (p.rho_f_nm / p.eps_f_rad_s + p.rho_n_nm / p.eps_n), 0.5);
}

}  // namespace
}  // namespace mrm::control
