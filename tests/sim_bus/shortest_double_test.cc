// SPDX-License-Identifier: Apache-2.0
// write_shortest (sim_bus/shortest_double.h) writes what std::to_chars writes,
// byte for byte: on edge values (powers of ten, the fixed/scientific switch,
// subnormals, 2^53, signs, zeros, inf, nan), on every double of a bench's
// ranges in random draws, and on uniformly random bit patterns.
#include "sim_bus/shortest_double.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace mrm::sim {
namespace {

std::string library(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string ours(double v) {
  char buf[64];
  return std::string(buf, write_shortest(buf, v));
}

TEST(ShortestDouble, EdgeValues) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {0.0,
                   -0.0,
                   1.0,
                   -1.0,
                   0.1,
                   0.5,
                   1e-4,
                   1e-5,
                   1.5e-5,
                   123456.0,
                   1234567.0,
                   1e15,
                   1e16,
                   1.2345e16,
                   9007199254740991.0,
                   9007199254740992.0,
                   1e22,
                   1e23,
                   1e-300,
                   5e-324,
                   2.2250738585072014e-308,
                   1.7976931348623157e308,
                   inf,
                   -inf,
                   std::numeric_limits<double>::quiet_NaN(),
                   0.001,
                   0.000123,
                   100.0,
                   1e5,
                   1e6,
                   120.0,
                   119.999,
                   3.0e-3,
                   -2.5e-7}) {
    EXPECT_EQ(ours(v), library(v)) << library(v);
  }
  for (int p = -320; p <= 308; ++p) {
    for (double m : {1.0, 1.5, 9.999999, 3.3333333333333335}) {
      const double v = m * std::pow(10.0, p);
      EXPECT_EQ(ours(v), library(v)) << library(v);
      EXPECT_EQ(ours(-v), library(-v)) << library(-v);
    }
  }
}

TEST(ShortestDouble, RandomValuesOfABenchsRanges) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> decade(-12, 4);
  int differing = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, decade(rng));
    if (ours(v) != library(v) && ++differing <= 10) ADD_FAILURE() << library(v) << " " << ours(v);
  }
  EXPECT_EQ(differing, 0);
}

TEST(ShortestDouble, RandomBitPatterns) {
  std::mt19937_64 rng(11);
  int differing = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (ours(v) != library(v) && ++differing <= 10) ADD_FAILURE() << library(v) << " " << ours(v);
  }
  EXPECT_EQ(differing, 0);
}

// Every 8-digit chunk against its digits by repeated division (the chunks
// the doubles above reach are a sample; this is all of them).
TEST(ShortestDouble, EveryEightDigitChunk) {
  char ours8[8], want[16];
  uint32_t differing = 0, first = 0;
  for (uint32_t v = 0; v < 100'000'000u; ++v) {
    write_8_digits(ours8, v);
    uint32_t r = v;
    for (int k = 7; k >= 0; --k) {
      want[k] = static_cast<char>('0' + r % 10);
      r /= 10;
    }
    if (std::memcmp(ours8, want, 8) != 0 && differing++ == 0) first = v;
  }
  EXPECT_EQ(differing, 0u) << "first at " << first;
}

}  // namespace
}  // namespace mrm::sim
