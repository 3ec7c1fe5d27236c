// SPDX-License-Identifier: Apache-2.0
// linear_eso.h and velocity_filter.h. The ESO observes a double integrator
// x1'' = u_e + h(t), simulated exactly (closed-form within fine substeps),
// driven by a known u_e held over each control period.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "firmware/control/linear_eso.h"
#include "firmware/control/math.h"
#include "firmware/control/velocity_filter.h"

namespace mrm::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

// x1'' = u + c + a t with u held over [t, t + dt]: exact update.
struct DoubleIntegrator {
  double x1 = 0.0, x2 = 0.0;
  void advance(double u, double c, double a, double t0, double h, int substeps) {
    const double dt = h / substeps;
    for (int i = 0; i < substeps; ++i) {
      const double t = t0 + i * dt;
      const double acc = u + c + a * t;
      x1 += x2 * dt + 0.5 * acc * dt * dt + a * dt * dt * dt / 6.0;
      x2 += acc * dt + 0.5 * a * dt * dt;
    }
  }
};

double KnownInput(double t) { return 2.0 * std::sin(3.0 * t); }

// Runs the ESO against the plant with disturbance c + a t; calls check(t, eso)
// after each update.
template <typename Check>
void RunEso(double w0, double h, double c, double a, double duration, Check check) {
  DoubleIntegrator plant;
  plant.x1 = 0.1;
  plant.x2 = -0.2;
  LinearEso eso;
  eso.reset(plant.x1, plant.x2, 0.0);
  const int n = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const double u = KnownInput(t);
    eso.update(plant.x1, u, w0, h);
    plant.advance(u, c, a, t, h, 20);
    if (!check(t + h, eso, plant)) return;
  }
}

TEST(LinearEso, OneUpdateByHand) {
  // x = [0, 1, 2], q = 0.01, u_e = 3, w0 = 100, h = 1e-3: innovation 0.01.
  LinearEso eso;
  eso.reset(0.0, 1.0, 2.0);
  eso.update(0.01, 3.0, 100.0, 1e-3);
  EXPECT_DOUBLE_EQ(eso.x1(), 1e-3 * (1.0 + 300.0 * 0.01));            // 4e-3
  EXPECT_DOUBLE_EQ(eso.x2(), 1.0 + 1e-3 * (2.0 + 3.0 + 3e4 * 0.01));  // 1.305
  EXPECT_DOUBLE_EQ(eso.x3(), 2.0 + 1e-3 * 1e6 * 0.01);                // 12
}

TEST(LinearEso, ConstantDisturbanceConvergesWithinOnePercentAfter100ms) {
  const double w0 = 200.0, h = 1e-3, hd = 5.0;
  double x3_at_100ms = 0.0, worst_after = 0.0;
  RunEso(w0, h, hd, 0.0, 0.3, [&](double t, const LinearEso& eso, const DoubleIntegrator&) {
    if (std::fabs(t - 0.1) < 0.5 * h) x3_at_100ms = eso.x3();
    if (t >= 0.1 - 0.5 * h) worst_after = std::fmax(worst_after, std::fabs(eso.x3() - hd));
    return true;
  });
  EXPECT_NEAR(x3_at_100ms, hd, 0.01 * hd);
  EXPECT_LT(worst_after, 0.01 * hd);
}

TEST(LinearEso, RampDisturbanceTrackingErrorWithinNoteBound) {
  // h(t) = a t, a = 20 rad/s^3. The continuous error dynamics with poles at
  // -w0 (triple) settle at x3_err = 3 a / w0 (= 0.3 rad/s^2 here). Forward
  // Euler at w0 h = 0.2 and sampling shift this by O(w0 h); allow 1.5x the
  // continuous bound for that discretisation, and require at least 0.5x so the
  // test shows the bound is the right order, not just loose.
  const double w0 = 200.0, h = 1e-3, a = 20.0;
  const double bound = 3.0 * a / w0;
  double worst = 0.0, least = 1e9;
  RunEso(w0, h, 0.0, a, 2.0, [&](double t, const LinearEso& eso, const DoubleIntegrator&) {
    if (t >= 0.2) {
      // x3 estimates h at the sample time of its innovation, t - h.
      const double err = std::fabs(eso.x3() - a * t);
      worst = std::fmax(worst, err);
      least = std::fmin(least, err);
    }
    return true;
  });
  EXPECT_LT(worst, 1.5 * bound);
  EXPECT_GT(least, 0.5 * bound);
  std::printf("ramp a = %g: |x3 - h| in [%.4g, %.4g], note bound 3a/w0 = %.4g\n", a, least, worst,
              bound);
}

TEST(LinearEso, StatesTrackPositionAndVelocity) {
  // Forward Euler against the sampled plant: x1 gains (h^2/2) x1'' per period
  // that the x1 update does not model, so in steady state x2_hat leads the
  // true velocity by (h/2) x1'' (here (h/2)(u + 5), up to 2.8e-3 rad/s) while
  // x1_hat and x3_hat are unbiased. Checked against that corrected value.
  const double w0 = 200.0, h = 1e-3, c = 5.0;
  RunEso(w0, h, c, 0.0, 0.5, [&](double t, const LinearEso& eso, const DoubleIntegrator& p) {
    if (t > 0.1) {
      const double acc = KnownInput(t - h) + c;  // over the last period
      EXPECT_NEAR(eso.x2(), p.x2 + 0.5 * h * acc, 1e-4) << t;
      EXPECT_NEAR(eso.x1(), p.x1, 2e-6) << t;
      EXPECT_NEAR(eso.x3(), c, 0.02) << t;
    }
    return true;
  });
}

TEST(LinearEso, DivergesForW0hAboveTwo) {
  // Forward Euler: the observer's eigenvalues are 1 - w0 h (triple), |.| > 1
  // for w0 h > 2.
  const double h = 1e-3, w0 = 2.5 / h;
  double last = 0.0;
  RunEso(w0, h, 5.0, 0.0, 0.2, [&](double, const LinearEso& eso, const DoubleIntegrator&) {
    last = eso.x3();
    return std::isfinite(last) && std::fabs(last) < 1e12;
  });
  EXPECT_FALSE(std::isfinite(last) && std::fabs(last) < 1e12) << last;
  // ... and at w0 h = 1.9 it still converges (slowly, oscillating).
  double final_err = 1e9;
  RunEso(1.9 / h, h, 5.0, 0.0, 1.0, [&](double, const LinearEso& eso, const DoubleIntegrator&) {
    final_err = std::fabs(eso.x3() - 5.0);
    return true;
  });
  EXPECT_LT(final_err, 0.05);
}

TEST(VelocityFilter, AlphaIsExactDiscretisation) {
  // alpha = 1 - exp(-2 pi 150 Hz 1 ms) = 1 - exp(-0.3 pi) = 0.61033886...
  VelocityFilter f;
  f.configure(150.0, 1e-3);
  f.reset(0.0, 0.0);
  EXPECT_DOUBLE_EQ(f.update(1e-3), 0.610338862624653205);  // raw = 1 rad/s
  EXPECT_DOUBLE_EQ(f.value(), 0.610338862624653205);
  // Second step with raw = 1 again: v = alpha + (1 - alpha) alpha.
  const double alpha = 0.610338862624653205;
  EXPECT_DOUBLE_EQ(f.update(2e-3), alpha + (1.0 - alpha) * alpha);
  // Another cut-off, other period: 1 - exp(-2 pi 10 * 0.01).
  f.configure(10.0, 0.01);
  f.reset(0.0, 0.0);
  EXPECT_DOUBLE_EQ(f.update(0.01), 1.0 - std::exp(-2.0 * kPi * 0.1));
}

TEST(VelocityFilter, RampConvergesToTrueVelocity) {
  VelocityFilter f;
  const double h = 1e-3, v = -0.37;
  f.configure(150.0, h);
  f.reset(0.2, 0.0);
  double out = 0.0;
  for (int k = 1; k <= 200; ++k) out = f.update(0.2 + v * k * h);
  EXPECT_NEAR(out, v, 1e-12);
  // Reset at a sample that moves at the true velocity, and fed that same
  // sample first (as the joint module does): no transient at all.
  f.reset(0.0, v);
  for (int k = 0; k <= 5; ++k) EXPECT_NEAR(f.update(v * k * h), v, 1e-12);
}

// A missed sample (skip): the next difference spans the gap and the filter
// runs once per period, so a ramp reads at its true velocity across it; the
// difference over two periods read as one would be twice the velocity.
TEST(VelocityFilter, SkippedSamplesSpanTheGap) {
  VelocityFilter f;
  const double h = 1e-3, v = 0.8, alpha = first_order_lowpass_gain(150.0, h);
  f.configure(150.0, h);
  f.reset(0.0, v);  // and fed that sample first (RampConvergesToTrueVelocity)
  EXPECT_NEAR(f.update(0.0), v, 1e-12);
  EXPECT_NEAR(f.update(v * h), v, 1e-12);
  f.skip(1);  // the sample at 2h is lost
  EXPECT_NEAR(f.update(3 * v * h), v, 1e-12);
  f.skip(2);
  EXPECT_NEAR(f.update(6 * v * h), v, 1e-12);
  // By hand from rest: raw = q / (3h), fed three times.
  f.reset(0.0, 0.0);
  f.skip(2);
  const double raw = 3e-3 / (3 * h);
  double want = 0.0;
  for (int i = 0; i < 3; ++i) want += alpha * (raw - want);
  EXPECT_DOUBLE_EQ(f.update(3e-3), want);
  // The gap is used once: the next sample is one period on again.
  EXPECT_DOUBLE_EQ(f.update(4e-3), want + alpha * (1e-3 / h - want));
}

// A step without a measurement: the model alone (no innovation), x3 kept.
TEST(LinearEso, PredictByHand) {
  LinearEso eso;
  eso.reset(0.5, 1.0, 2.0);
  eso.predict(3.0, 1e-3);
  EXPECT_DOUBLE_EQ(eso.x1(), 0.5 + 1e-3 * 1.0);
  EXPECT_DOUBLE_EQ(eso.x2(), 1.0 + 1e-3 * (2.0 + 3.0));
  EXPECT_DOUBLE_EQ(eso.x3(), 2.0);
}

}  // namespace
}  // namespace mrm::control
