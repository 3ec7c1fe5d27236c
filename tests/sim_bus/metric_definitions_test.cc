// SPDX-License-Identifier: Apache-2.0
// The metrics' definitions (sim_bus/metrics.h) on synthetic signals whose
// answer is known in closed form: the torque's total variation, the split of
// the velocity error into quiet / reversal / near-event samples, the 99th
// percentile at its exact rank, and the oscillation figure against the
// high-pass filter's analytic gain. Each expected value is computed here from
// the definition, not read back from a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "sim_bus/metrics.h"

namespace mrm::sim {
namespace {

constexpr double kH = 1e-3;
constexpr double kSettle = 5.0;  // MetricsOptions' default
constexpr int kLast = 65000;     // samples at k * kH, k = 0..kLast: 60 s after settle

// One joint's records from fill(t, &joint) for t = k kH, k = 0..kLast.
JointMetrics run(const std::function<void(double, JointCycle*)>& fill,
                 std::vector<EventWindow> windows = {}) {
  MetricsAccumulator acc(1, kH, std::move(windows));
  CycleRecord r;
  r.n = 1;
  for (int k = 0; k <= kLast; ++k) {
    r.t = k * kH;
    r.joint[0] = JointCycle{};
    fill(r.t, &r.joint[0]);
    acc.add(r);
  }
  return acc.finish()[0];
}

// Samples kept: t >= settle.
constexpr int kKept = kLast - static_cast<int>(kSettle / kH) + 1;
static_assert(kKept == 60001, "60 s of samples and the one at 65 s");

TEST(MetricDefinitions, TorqueTotalVariationOfASineIsFourAmplitudesAPeriod) {
  // 1 Hz, amplitude 2 Nm, sampled on its peaks (250 samples a quarter): each
  // period's variation is exactly 4 A, 60 periods over the 60 s span.
  const double a = 2.0, f = 1.0;
  const JointMetrics m =
      run([&](double t, JointCycle* j) { j->tau_nm = a * std::sin(2 * M_PI * f * t); });
  EXPECT_NEAR(m.torque_tv_nm_s, 4 * a * f, 1e-9);
}

TEST(MetricDefinitions, TorqueTotalVariationOfARampIsItsSlope) {
  const JointMetrics m = run([](double t, JointCycle* j) { j->tau_nm = -0.75 * t; });
  EXPECT_NEAR(m.torque_tv_nm_s, 0.75, 1e-9);
}

// The velocity error at each sample falls in one class: |qdot_des| below
// 5e-3 rad/s (reversal, whatever else), else within 3 s of an event (in the
// overall max only), else quiet. One probe sample of error 0.04 on a run of
// 0.01 everywhere, with an event at [30, 30.5] s (near: [27, 33.5] s).
struct Split {
  double quiet, reversal, max;
};
Split probe(double t_probe, double qdot_des) {
  const JointMetrics m = run(
      [&](double t, JointCycle* j) {
        const bool at = std::fabs(t - t_probe) < 0.5 * kH;
        j->qdot_des = at ? qdot_des : 0.1;
        j->qdot = j->qdot_des + (at ? 0.04 : 0.01);
      },
      {{30.0, 30.5, "tap"}});
  return {m.max_abs_vel_err_quiet_rad_s, m.max_abs_vel_err_reversal_rad_s, m.max_abs_vel_err_rad_s};
}

TEST(MetricDefinitions, QuietReversalAndEventSamplesAreSplitAtTheirBounds) {
  struct Case {
    double t, qdot_des;
    double quiet, reversal;
    const char* what;
  };
  const Case cases[] = {
      {12.0, 0.1, 0.04, 0.0, "quiet"},
      {26.999, 0.1, 0.04, 0.0, "1 ms before the event's margin: quiet"},
      {27.0, 0.1, 0.01, 0.0, "on the margin's start: near the event"},
      {33.5, 0.1, 0.01, 0.0, "on the margin's end: near the event"},
      {33.501, 0.1, 0.04, 0.0, "1 ms after the margin: quiet"},
      {40.0, 5e-3, 0.04, 0.0, "|qdot_des| on the reversal bound: not a reversal"},
      {40.0, -4.99e-3, 0.01, 0.04, "|qdot_des| under the bound: a reversal"},
      {30.2, 1e-3, 0.01, 0.04, "a reversal inside the event: a reversal"},
  };
  for (const Case& c : cases) {
    const Split s = probe(c.t, c.qdot_des);
    EXPECT_NEAR(s.quiet, c.quiet, 1e-12) << c.what;
    EXPECT_NEAR(s.reversal, c.reversal, 1e-12) << c.what;
    EXPECT_NEAR(s.max, 0.04, 1e-12) << c.what;
  }
}

TEST(MetricDefinitions, QuietMaxWithoutEventsIsTheMaxOutsideReversals) {
  const JointMetrics m = run([](double t, JointCycle* j) {
    j->qdot_des = std::cos(t);  // |qdot_des| < 5e-3 near t = pi/2 + k pi
    j->qdot = j->qdot_des + (std::fabs(j->qdot_des) < 5e-3 ? 1.0 : 0.1 * std::sin(t));
  });
  EXPECT_NEAR(m.max_abs_vel_err_reversal_rad_s, 1.0, 1e-12);
  // max |0.1 sin t| away from the reversals: at t = pi/2 + k pi, inside
  // them, so just outside: |cos t| = 5e-3 -> |sin t| = sqrt(1 - 2.5e-5).
  EXPECT_NEAR(m.max_abs_vel_err_quiet_rad_s, 0.1 * std::sqrt(1 - 2.5e-5), 1e-6);
}

// p99 is the sample of rank ceil(0.99 m) (1-based) in ascending order: with
// m = 60001 that is rank 59401, so 600 large samples leave it at 0 and 601
// reach it.
TEST(MetricDefinitions, P99IsTheSampleAtRankCeilPoint99M) {
  const int rank = static_cast<int>(std::ceil(0.99 * kKept));
  ASSERT_EQ(rank, 59401);
  for (int large : {kKept - rank, kKept - rank + 1}) {
    const JointMetrics m = run([&](double t, JointCycle* j) {
      const int k = static_cast<int>(std::lround(t / kH)) - static_cast<int>(kSettle / kH);
      // The large ones spread over the run (every 97th sample), not in a block.
      j->qdot = (k >= 0 && k % 97 == 0 && k / 97 < large) ? 1.0 : 0.0;
    });
    EXPECT_EQ(m.p99_abs_vel_err_rad_s, large > kKept - rank ? 1.0 : 0.0) << large << " large";
  }
}

TEST(MetricDefinitions, P99OfAPermutationOfOneToMIsItsRank) {
  const JointMetrics m = run([](double t, JointCycle* j) {
    const long k = std::lround(t / kH) - static_cast<long>(kSettle / kH);
    j->qdot = k < 0 ? 0.0 : static_cast<double>((k * 7919) % kKept + 1);  // 7919 prime
  });
  EXPECT_EQ(m.p99_abs_vel_err_rad_s, std::ceil(0.99 * kKept));
  EXPECT_EQ(m.max_abs_vel_err_rad_s, kKept);
}

// |H(f)| of the 2nd-order Butterworth high-pass at fc, bilinear with
// prewarping: the analog gain at the warped frequency ratio
// r = tan(pi f h) / tan(pi fc h): r^2 / sqrt(1 + r^4).
double highpass_gain(double f, double fc) {
  const double r = std::tan(M_PI * f * kH) / std::tan(M_PI * fc * kH);
  return r * r / std::sqrt(1 + r * r * r * r);
}

TEST(MetricDefinitions, OscillationOfASteadySineIsItsFilteredRms) {
  for (double f : {8.0, 10.0, 25.0, 100.0}) {
    const double a = 0.02;
    // Faded in over the first 2 s after settle, so that the filter's start
    // (at rest on the first sample) rings on nothing; then a whole number of
    // periods in every 1 s window: the steady gain exactly.
    const JointMetrics m = run([&](double t, JointCycle* j) {
      j->qdot = a * std::min(1.0, (t - kSettle) / 2.0) * std::sin(2 * M_PI * f * t);
    });
    const double want = a / std::sqrt(2.0) * highpass_gain(f, 5.0);
    EXPECT_NEAR(m.osc_rms_rad_s, want, 1e-4 * want) << f << " Hz";
    EXPECT_NEAR(m.osc_quiet_rms_rad_s, m.osc_rms_rad_s, 1e-15) << "no events: the same figure";
  }
}

TEST(MetricDefinitions, OscillationWindowIsOneSecondAndFindsTheBurst) {
  // Two 20 Hz bursts, 0.5 s long: the second twice the amplitude. The worst
  // 1 s window holds the whole of the second: RMS = gain * 2a / sqrt(2) *
  // sqrt(0.5 s / 1 s).
  const double a = 0.01;
  const JointMetrics m = run([&](double t, JointCycle* j) {
    const double s = std::sin(2 * M_PI * 20.0 * t);
    j->qdot = (t >= 20 && t < 20.5) ? a * s : (t >= 40 && t < 40.5) ? 2 * a * s : 0.0;
  });
  const double want = highpass_gain(20.0, 5.0) * 2 * a / std::sqrt(2.0) * std::sqrt(0.5);
  EXPECT_NEAR(m.osc_rms_rad_s, want, 0.01 * want);
  EXPECT_GE(m.osc_window_s, 39.5 - 0.01);
  EXPECT_LE(m.osc_window_s, 40.0 + 0.01);
}

}  // namespace
}  // namespace mrm::sim
