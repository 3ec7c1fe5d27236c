// SPDX-License-Identifier: Apache-2.0
// The friction-scale observer (firmware/control/friction_scale_observer.h)
// and the feed-forward's model with its Stribeck term at the measured
// velocity, each against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/friction_compensation.h"
#include "firmware/control/friction_scale_observer.h"

namespace mrm::control {
namespace {

constexpr double kH = 1e-3;
constexpr double kB0 = 1.0 / 1.2e-3;  // 1 / (Im gamma) of the bench

FrictionScaleObserver observer(double gain = 0.2) {
  FrictionScaleObserver o;
  o.configure(gain, 0.4, 1.8, 0.03, 0.2);
  return o;
}

// The ESO's x3 when the law feeds scale * f_model forward and the true
// friction is lambda * f_model: b0 (f_hat - f).
double x3_of(double scale, double lambda, double f_model) {
  return kB0 * (scale - lambda) * f_model;
}

TEST(FrictionScale, StartsAtOneAndStepsAsTheNormalisedGradient) {
  FrictionScaleObserver o = observer();
  EXPECT_EQ(o.scale(), 1.0);
  const double f = 0.06;
  o.update(x3_of(1.0, 1.6, f), kB0, f, kH);
  // scale -= h g (f_hat - f) f / (f^2 + floor^2) = 1e-3 0.2 (0.6 f) f / (f^2 + 0.03^2)
  EXPECT_NEAR(o.scale(), 1.0 + 1e-3 * 0.2 * 0.6 * f * f / (f * f + 0.03 * 0.03), 1e-15);
}

TEST(FrictionScale, ConvergesToTheTrueScaleAtItsRate) {
  for (double lambda : {0.5, 1.6}) {
    FrictionScaleObserver o = observer();
    const double f = 0.06;
    for (int k = 0; k < 30000; ++k) {                     // 30 s, 6 time constants at f >> floor
      const double sign = ((k / 2000) % 2) ? -1.0 : 1.0;  // the trajectory reverses
      o.update(x3_of(o.scale(), lambda, sign * f), kB0, sign * f, kH);
    }
    EXPECT_NEAR(o.scale(), lambda, 0.01 * lambda) << "lambda " << lambda;
  }
}

TEST(FrictionScale, ProjectionKeepsTheEstimateInItsSet) {
  FrictionScaleObserver o = observer(50.0);
  for (int k = 0; k < 5000; ++k) o.update(x3_of(o.scale(), 5.0, 0.06), kB0, 0.06, kH);
  EXPECT_EQ(o.scale(), 1.8);
  for (int k = 0; k < 5000; ++k) o.update(x3_of(o.scale(), 0.0, 0.06), kB0, 0.06, kH);
  EXPECT_EQ(o.scale(), 0.4);
}

TEST(FrictionScale, AppliesOneInsideItsBandTheEstimateBeyondTwice) {
  FrictionScaleObserver o = observer(1.0);
  const auto drive_to = [&](double target) {
    for (int k = 0; k < 200000 && std::fabs(o.scale() - target) > 1e-6; ++k) {
      o.update(x3_of(o.scale(), target, 0.06), kB0, 0.06, kH);
    }
  };
  drive_to(1.15);
  EXPECT_EQ(o.applied(), 1.0);  // exactly: the law is then the one without the observer
  drive_to(0.7);                // |d| = 0.3: halfway through the blend
  EXPECT_NEAR(o.applied(), 1.0 - 0.3 * 0.5, 1e-5);
  drive_to(1.5);
  EXPECT_NEAR(o.applied(), 1.5, 1e-6);
  o.reset();
  EXPECT_EQ(o.scale(), 1.0);
}

TEST(FrictionScale, ModelWithStribeckAtTheMeasuredVelocity) {
  const FrictionEstimate est{12e-3, 30e-3, 40e-3, 20.0};
  const double v = 0.13, w = 0.1;
  EXPECT_NEAR(friction_model_measured(est, v, w, 5e-3),
              12e-3 * v + (30e-3 + 40e-3 * std::exp(-20.0 * v * v)) * 1.0, 1e-15);
  // Inside the reversal window the sign is sat(w / v_eps), whatever v is.
  EXPECT_NEAR(friction_model_measured(est, -0.01, 2.5e-3, 5e-3),
              12e-3 * -0.01 + (30e-3 + 40e-3 * std::exp(-20.0 * 1e-4)) * 0.5, 1e-15);
  // At v = w it is the feed-forward of step 4.
  EXPECT_DOUBLE_EQ(friction_model_measured(est, w, w, 5e-3),
                   friction_feedforward(est, w, w, 5e-3).f_hat);
}

}  // namespace
}  // namespace mrm::control
