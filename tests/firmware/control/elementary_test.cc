// SPDX-License-Identifier: Apache-2.0
// The firmware's elementary functions (firmware/control/elementary.h) against
// glibc, and the edges where they must not call libm: the law's bits must not
// depend on the target's libm (firmware/mcu checks host == Cortex-M7).
#include "firmware/control/elementary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace mrm::control {
namespace {

double ulps(double a, double b) {
  if (a == b) return 0.0;
  return std::fabs(a - b) / std::fabs(std::nextafter(b, 2.0 * b + 1.0) - b);
}

TEST(Elementary, AgreesWithLibmToAFewUlp) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  double e = 0, l = 0, s = 0, p = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = (i % 3 == 0 ? 700.0 : i % 3 == 1 ? 5.0 : 1e-4) * u(rng);
    e = std::fmax(e, ulps(elementary::exp(x), std::exp(x)));
    const double y = std::exp(60.0 * u(rng));  // 1e-26 .. 1e26
    l = std::fmax(l, ulps(elementary::log(y), std::log(y)));
    const double z = (i % 2 ? 1e5 : 2.0) * u(rng);
    double sn, cs;
    elementary::sincos(z, &sn, &cs);
    s = std::fmax(s, std::fmax(std::fabs(sn - std::sin(z)), std::fabs(cs - std::cos(z))));
    // pow over the law's range: |e| 1e-9..10 rad, exponents r-2 .. r (r = q/p in (0.5, 1)).
    const double b = std::exp(-20.7 + 23.0 * pos(rng)), a = -1.5 + 2.5 * pos(rng);
    p = std::fmax(p, ulps(elementary::pow(b, a), std::pow(b, a)));
  }
  // Measured 2026-12-15: exp 1, log 1, sin/cos 1.1e-16 absolute, pow 17 ulp.
  EXPECT_LE(e, 2.0);
  EXPECT_LE(l, 2.0);
  EXPECT_LE(s, 2.3e-16);
  EXPECT_LE(p, 20.0);
  RecordProperty("pow_max_ulp", std::to_string(p));
  std::printf("max error: exp %.2f ulp, log %.2f ulp, sin/cos %.3g, pow %.2f ulp\n", e, l, s, p);
}

TEST(Elementary, EdgesWithoutLibm) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(elementary::exp(710.0), inf);
  EXPECT_EQ(elementary::exp(-746.0), 0.0);
  EXPECT_EQ(elementary::exp(-740.0), std::exp(-740.0));  // subnormal result
  EXPECT_LE(ulps(elementary::exp(709.5), std::exp(709.5)), 2.0);
  EXPECT_TRUE(std::isnan(elementary::exp(NAN)));
  EXPECT_EQ(elementary::log(0.0), -inf);
  EXPECT_TRUE(std::isnan(elementary::log(-1.0)));
  EXPECT_EQ(elementary::log(1.0), 0.0);
  EXPECT_EQ(elementary::log(4.9e-324), std::log(4.9e-324));  // subnormal input
  EXPECT_EQ(elementary::pow(0.0, 0.6), 0.0);
  EXPECT_EQ(elementary::pow(0.0, -0.4), inf);
  EXPECT_EQ(elementary::pow(2.0, 0.0), 1.0);
  EXPECT_TRUE(std::isnan(elementary::pow(-1.0, 0.5)));
  EXPECT_TRUE(std::isnan(elementary::sin(inf)));
  // Large arguments (a trajectory after days): the exact fmod by the double
  // 2 pi first, within the ulp of the argument.
  const double big = 3.0e6 + 0.25;
  EXPECT_NEAR(elementary::sin(big), std::sin(big), 1e-9);
  EXPECT_NEAR(elementary::cos(big), std::cos(big), 1e-9);
}

}  // namespace
}  // namespace mrm::control
