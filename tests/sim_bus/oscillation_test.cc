// SPDX-License-Identifier: Apache-2.0
// The oscillation metric (osc_rms_rad_s: the largest 1 s-window RMS of the
// velocity error above 5 Hz) on synthetic velocity errors fed through the
// accumulator as the runner would: a 10 Hz burst must come out as its RMS
// (the 2nd-order Butterworth passes 10 Hz at 0.970), a slow drift as ~0.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim_bus/metrics.h"

namespace mrm::sim {
namespace {

constexpr double kH = 1e-3;

// 60 s of one joint with velocity error edot(t) (q and tau at rest).
JointMetrics run(const std::function<double(double)>& edot, std::vector<EventWindow> windows = {}) {
  MetricsAccumulator acc(1, kH, std::move(windows));
  CycleRecord r;
  r.n = 1;
  for (int k = 0; k <= 60000; ++k) {
    r.t = k * kH;
    r.joint[0].qdot = edot(r.t);
    r.joint[0].qdot_des = 0.0;
    acc.add(r);
  }
  return acc.finish()[0];
}

double slow(double t) { return 0.05 * std::sin(2 * M_PI * 0.05 * t); }  // 0.05 rad/s at 0.05 Hz

TEST(Oscillation, TenHertzBurstOnASlowSignalGivesItsRms) {
  const double a = 0.01, t0 = 30.0;  // 10 Hz, 0.01 rad/s amplitude, for one second from 30 s
  const JointMetrics m = run([&](double t) {
    const double burst = (t >= t0 && t < t0 + 1.0) ? a * std::sin(2 * M_PI * 10.0 * (t - t0)) : 0;
    return slow(t) + burst;
  });
  const double rms = a / std::sqrt(2.0);
  EXPECT_NEAR(m.osc_rms_rad_s, rms, 0.05 * rms) << "ratio " << m.osc_rms_rad_s / rms;
  // Measured 0.959 of the RMS: the filter's 0.970 at 10 Hz, and the ringing at
  // the burst's abrupt start and end that falls outside the 1 s window.
  EXPECT_NEAR(m.osc_window_s, t0, 0.05);
}

TEST(Oscillation, PureSlowSignalGivesAboutZero) {
  const JointMetrics m = run(slow);
  // 0.05 rad/s at 0.05 Hz: the filter leaves (0.05/5)^2 = 1e-4 of it, a
  // 20 s sine whose worst 1 s window is centred on a peak: RMS = amplitude *
  // sqrt(1/2 + sin(w) / (2 w)), w = 2 pi 0.05 Hz * 1 s. Measured 4.979e-6
  // against 4.979e-6 (the gain's warping is below 1e-4 here).
  const double w = 2 * M_PI * 0.05;
  const double want = 0.05 * 1e-4 * std::sqrt(0.5 + std::sin(w) / (2 * w));
  EXPECT_NEAR(m.osc_rms_rad_s, want, 0.01 * want);
}

TEST(Oscillation, OnlyFromSettleTime) {
  // A 10 Hz oscillation that stops at 4 s (before settle_s = 5 s) is not counted.
  const JointMetrics m =
      run([](double t) { return t < 4.0 ? 0.01 * std::sin(20 * M_PI * t) : 0.0; });
  EXPECT_LT(m.osc_rms_rad_s, 1e-9);
}

TEST(Oscillation, QuietVariantSkipsWindowsNearEvents) {
  // A burst inside an event window: in osc_rms, not in the quiet figure.
  const JointMetrics m =
      run([](double t) { return (t >= 30 && t < 31) ? 0.01 * std::sin(20 * M_PI * t) : slow(t); },
          {{29.5, 31.5, "tap"}});
  EXPECT_GT(m.osc_rms_rad_s, 6e-3);
  EXPECT_LT(m.osc_quiet_rms_rad_s, 1e-5);
}

TEST(Oscillation, WindowHelperReportsNothingWhenTooShort) {
  double start = -1;
  EXPECT_EQ(max_window_hf_rms(std::vector<double>(500, 1.0), kH, 7.0, 5.0, 1.0, 0.01, &start), 0.0);
  EXPECT_EQ(start, 7.0);
}

}  // namespace
}  // namespace mrm::sim
