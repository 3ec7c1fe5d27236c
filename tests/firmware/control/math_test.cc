// SPDX-License-Identifier: Apache-2.0
// math.h: sat, sgn, clip, sig_pow, all_finite against literal values.
#include "firmware/control/math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mrm::control {
namespace {

TEST(Math, SgnIsMinusOneZeroOrOne) {
  EXPECT_EQ(sgn(3.5), 1.0);
  EXPECT_EQ(sgn(1e-300), 1.0);
  EXPECT_EQ(sgn(-2.0), -1.0);
  EXPECT_EQ(sgn(-1e-300), -1.0);
  EXPECT_EQ(sgn(0.0), 0.0);
  EXPECT_EQ(sgn(-0.0), 0.0);
}

TEST(Math, SatClipsToUnitInterval) {
  EXPECT_EQ(sat(0.5), 0.5);
  EXPECT_EQ(sat(-0.25), -0.25);
  EXPECT_EQ(sat(1.0), 1.0);
  EXPECT_EQ(sat(2.0), 1.0);
  EXPECT_EQ(sat(-3.0), -1.0);
  EXPECT_EQ(sat(0.0), 0.0);
  EXPECT_EQ(sat(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_EQ(sat(-std::numeric_limits<double>::infinity()), -1.0);
}

TEST(Math, ClipClipsToSymmetricLimit) {
  EXPECT_EQ(clip(0.7, 0.5), 0.5);
  EXPECT_EQ(clip(-0.7, 0.5), -0.5);
  EXPECT_EQ(clip(0.2, 0.5), 0.2);
  EXPECT_EQ(clip(-0.2, 0.5), -0.2);
  EXPECT_EQ(clip(0.5, 0.5), 0.5);
  EXPECT_EQ(clip(3.0, 0.0), 0.0);
}

TEST(Math, SigPowIsOddAndFiniteForNegativeBase) {
  // pow(-8, 1/3.) is NaN in floating point; sig(-8)^(1/3) is -2.
  EXPECT_TRUE(std::isnan(std::pow(-8.0, 1.0 / 3.0)));
  EXPECT_NEAR(sig_pow(-8.0, 1.0 / 3.0), -2.0, 1e-15);
  EXPECT_NEAR(sig_pow(8.0, 1.0 / 3.0), 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(sig_pow(-0.25, 0.5), -0.5);
  EXPECT_DOUBLE_EQ(sig_pow(-4.0, 1.5), -8.0);
  EXPECT_DOUBLE_EQ(sig_pow(9.0, 0.5), 3.0);
  // 0.01^0.6 = 10^-1.2
  EXPECT_DOUBLE_EQ(sig_pow(-0.01, 0.6), -0.0630957344480193249);
  EXPECT_EQ(sig_pow(0.0, 0.6), 0.0);
  EXPECT_EQ(sig_pow(-0.0, 0.6), 0.0);
  EXPECT_TRUE(std::isfinite(sig_pow(-1e-300, 0.6)));
  EXPECT_TRUE(std::isfinite(sig_pow(-1e300, 0.6)));
}

TEST(Math, AllFinite) {
  const double ok[3] = {0.0, -1e300, 1e-310};
  EXPECT_TRUE(all_finite(ok, 3));
  const double nan[3] = {0.0, std::nan(""), 1.0};
  EXPECT_FALSE(all_finite(nan, 3));
  const double inf[2] = {-std::numeric_limits<double>::infinity(), 1.0};
  EXPECT_FALSE(all_finite(inf, 2));
  EXPECT_TRUE(all_finite(nan, 0));
}

}  // namespace
}  // namespace mrm::control
