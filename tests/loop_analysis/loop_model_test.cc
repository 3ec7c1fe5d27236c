// SPDX-License-Identifier: Apache-2.0
// The linearised loop of loop_analysis against the firmware itself, and
// the stability margins of the shipped gains over every arm the modules can
// build (docs/loop-analysis.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "bench_config/bench_loader.h"
#include "bench_config/family_check.h"
#include "firmware/control/adrc_controller.h"
#include "firmware/control/friction_compensation.h"
#include "loop_analysis/closed_loop_model.h"
#include "tests/support/shipped_bench.h"

namespace mrm::analysis {
namespace {

// The single joint the model describes, integrated independently of the
// model (RK4, 200 substeps per period): rotor Jm = Im gamma^2 behind a rigid
// sensor carrying link inertia M, friction f(v) = f0 + c (v - w) at the
// motor, the command held over the period, the sensor sampled at its end.
struct TestJoint {
  double m, jm, gamma, c, f0, w;
  double q = 0.0, qd = 0.0;
  double accel(double tau, double v) const { return gamma * (tau - f0 - c * (v - w)) / (m + jm); }
  void advance(double tau, double h) {
    const int steps = 200;
    const double dt = h / steps;
    for (int i = 0; i < steps; ++i) {
      const double k1q = qd, k1v = accel(tau, qd);
      const double k2q = qd + 0.5 * dt * k1v, k2v = accel(tau, qd + 0.5 * dt * k1v);
      const double k3q = qd + 0.5 * dt * k2v, k3v = accel(tau, qd + 0.5 * dt * k2v);
      const double k4q = qd + dt * k3v, k4v = accel(tau, qd + dt * k3v);
      q += dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  // Link-side sensor torque: M q'' = tau_s.
  double sensor(double tau) const { return m * accel(tau, qd); }
};

control::JointControlParams TestParams() {
  control::JointControlParams p;  // the declared defaults (condition one)
  p.eso_ramp_s = 0.0;             // the model describes the loop after its start
  p.adapt_gain = 0.0;             // adaptation (K h = 1e-7 per step) is not modelled
  p.torque_fb_start_s = 0.0;      // nor the start rule
  return p;
}

// Runs the firmware law around the test joint twice from the same start, once
// with a velocity kick at step kKickStep, and the linear model from the same
// kick. The law is linear around its operating point, so the difference of
// the two runs is the kick's response; returns its largest distance from the
// model's, relative to the response's peak.
constexpr int kKickStep = 300;  // after the start transient
double FirmwareVsModel(const LoopPoint& at, double* peak_error,
                       const control::JointControlParams& p = TestParams()) {
  const double jm = p.rotor_inertia_kgm2 * p.gear_ratio * p.gear_ratio;
  const double w = at.velocity_rad_s, h = p.period_s;
  // f0: the law's own feed-forward at w, so that e = 0 is an equilibrium.
  const double sigma = std::clamp(w / p.friction_v_eps_rad_s, -1.0, 1.0);
  const double f0 =
      at.friction_scale *
      (p.bf_hat_nms_per_rad * w +
       (p.fc_hat_nm + p.fs_hat_nm * std::exp(-p.ftau_hat_s2_per_rad2 * w * w)) * sigma);
  const double kick = 1e-5;  // rad/s: keeps |e| << tsm_delta (the TSM's linear zone)
  double e_run[2][kKickStep + 400];
  for (int run = 0; run < 2; ++run) {
    control::AdrcController law(p);
    TestJoint joint{at.carried_inertia_ratio * jm, jm, p.gear_ratio, at.friction_slope_nms, f0, w};
    joint.q = 0.3;
    joint.qd = w;
    double tau_prev = f0;
    law.reset({joint.q, joint.sensor(tau_prev)}, {joint.q, w, 0.0});
    for (int k = 0; k < kKickStep + 400; ++k) {
      if (run == 1 && k == kKickStep) joint.qd += kick;
      const control::ControlOutput out =
          law.hrt_step({joint.q, joint.sensor(tau_prev)}, {0.3 + w * k * h, w, 0.0});
      EXPECT_TRUE(out.finite);
      e_run[run][k] = out.e;
      joint.advance(out.tau_applied_nm, h);
      tau_prev = out.tau_applied_nm;
    }
  }
  LoopVector x = LoopVector::Zero();
  x[kQdot] = kick;
  double worst = 0.0, peak = 0.0;
  for (int k = kKickStep; k < kKickStep + 400; ++k) {
    const double response = e_run[1][k] - e_run[0][k];
    worst = std::max(worst, std::fabs(response - x[kQ]));
    peak = std::max(peak, std::fabs(x[kQ]));
    x = loop_step(p, at, LawVariant::kFirmware, x);
  }
  *peak_error = peak;
  return worst / peak;
}

TEST(LoopModel, MatchesTheFirmwareLaw) {
  for (double ratio : {0.0, 1.25, 10.0, 50.0}) {
    for (double c : {-0.15, 0.013, 2.0}) {
      for (double w : {0.1, 0.3}) {
        double peak = 0.0;
        const double rel = FirmwareVsModel({ratio, c, w}, &peak);
        EXPECT_GT(peak, 1e-9) << "the kick must move the joint";
        EXPECT_LT(rel, 5e-4) << "M/Jm " << ratio << " c " << c << " w " << w;
      }
    }
  }
}

// With the friction-scale observer pinned at a scale (its projection set to
// one point) and the Stribeck term at the measured velocity (step 4'), the
// model's feed-forward slope lambda b_f + (lambda^n - 1) c_stribeck is the
// firmware's.
TEST(LoopModel, MatchesTheFirmwareLawWithAFrictionScale) {
  control::JointControlParams p = TestParams();
  p.stribeck_velocity = control::StribeckVelocity::kMeasured;
  p.friction_scale_dip_exponent = 1.5;
  p.friction_scale_band = 0.2;
  // Each scale with the Stribeck dip of a true friction that scale x the estimates.
  for (const auto& [lambda, dip] : {std::pair{0.5, -0.05}, std::pair{1.6, -0.3}}) {
    p.friction_scale_gain_per_s = 1.0;
    p.friction_scale_min = p.friction_scale_max = lambda;
    for (double ratio : {0.0, 1.25, 10.0}) {
      for (double c : {dip, 0.013}) {
        LoopPoint at{ratio, c, 0.13};
        at.friction_scale = lambda;
        double peak = 0.0;
        const double rel = FirmwareVsModel(at, &peak, p);
        EXPECT_GT(peak, 1e-9);
        EXPECT_LT(rel, 5e-4) << "lambda " << lambda << " M/Jm " << ratio << " c " << c;
        // And the term is seen: the model at scale 1 does not match this firmware.
        at.friction_scale = 1.0;
        EXPECT_GT(FirmwareVsModel(at, &peak, p), 1e-3) << "lambda " << lambda;
      }
    }
  }
}

// The model is not vacuous: perturbing a gain the law uses moves it off the
// firmware (a model that ignored the ESO would pass the test above only if
// the ESO did nothing).
TEST(LoopModel, DetectsAModelThatDiffersFromTheFirmware) {
  const control::JointControlParams p = TestParams();
  control::JointControlParams other = p;
  other.eso_omega0_rad_s *= 0.7;
  const LoopPoint at{1.25, 0.013, 0.1};
  const LoopMatrix a = loop_matrix(p, at, LawVariant::kFirmware);
  const LoopMatrix b = loop_matrix(other, at, LawVariant::kFirmware);
  EXPECT_GT((a - b).norm(), 1e-3 * a.norm());
}

control::JointControlParams ShippedCondition(const std::string& name, int joint) {
  sim::BenchConfig bench;
  EXPECT_TRUE(test::LoadShippedBench(&bench));
  return bench.control.at(name).at(joint);
}

// The shipped gains keep the margins for every arm a module can be put in:
// carried inertia 0..60 Jm, friction slopes of the module's estimates +-30 %.
TEST(LoopModel, ShippedGainsKeepTheMarginsOverTheFamily) {
  for (const char* condition : {"one", "two", "three"}) {
    const control::JointControlParams p = ShippedCondition(condition, 0);
    const WorstCase wc = worst_case(p, FamilyRange{60.0, 0.3}, LawVariant::kFirmware);
    EXPECT_LE(wc.spectral_radius, kMaxSpectralRadius)
        << condition << " at M/Jm " << wc.at_radius.carried_inertia_ratio;
    EXPECT_GE(wc.min_damping, kMinDamping)
        << condition << " at M/Jm " << wc.at_damping.carried_inertia_ratio << ", "
        << wc.min_damping_hz << " Hz";
  }
}

// What the redesign fixed: the paper's structure (tau_s/gamma fed back whole,
// the ESO fed the stale sample) at the old bandwidth is stable on the light
// 2-joint bench (M/Jm ~ 1.25) and unstable once the joint carries a few times
// its rotor's inertia.
TEST(LoopModel, WholeTorqueFeedbackIsUnstableOnHeavierArms) {
  control::JointControlParams p = ShippedCondition("one", 0);
  p.eso_omega0_rad_s = 200.0;
  const LoopPoint bench{1.25, 0.013, 0.1};
  EXPECT_LT(spectrum(p, bench, LawVariant::kWholeTorqueFeedback).spectral_radius, 1.0);
  double first_unstable = -1.0;
  for (double ratio = 1.25; ratio <= 60.0; ratio *= 1.1) {
    if (spectrum(p, {ratio, 0.013, 0.1}, LawVariant::kWholeTorqueFeedback).spectral_radius > 1.0) {
      first_unstable = ratio;
      break;
    }
  }
  EXPECT_GT(first_unstable, 1.25);
  EXPECT_LT(first_unstable, 20.0);
}

// The grid the family check runs on covers what it claims: carried inertia
// from 0 to the range's end itself (60 Im gamma^2), no step wider than
// x1.25, and at every inertia the same velocities and friction slopes.
TEST(FamilyGrid, CoversZeroToTheRangesEndInSteps) {
  const control::JointControlParams p = ShippedCondition("one", 0);
  for (double end : {60.0, 10.0}) {
    std::vector<double> ratios;
    const std::vector<LoopPoint> grid = family_grid(p, FamilyRange{end, 0.3});
    for (const LoopPoint& at : grid) ratios.push_back(at.carried_inertia_ratio);
    std::sort(ratios.begin(), ratios.end());
    ratios.erase(std::unique(ratios.begin(), ratios.end()), ratios.end());
    EXPECT_EQ(ratios.front(), 0.0);
    EXPECT_EQ(ratios.back(), end);
    for (size_t i = 2; i < ratios.size(); ++i) {
      EXPECT_LE(ratios[i], ratios[i - 1] * 1.25 * (1 + 1e-12)) << "after " << ratios[i - 1];
    }
    EXPECT_LE(ratios[1], 0.05);
    EXPECT_EQ(grid.size() % ratios.size(), 0u);
  }
}

// The friction slopes of the grid are the extremes over the 16 corners of
// the module's estimates off by +-30 %, and their midpoint: the slope here
// is the firmware's own friction model (friction_feedforward at v = w)
// differentiated numerically, not the grid's closed form.
TEST(FamilyGrid, FrictionSlopesSpanTheSixteenCornersOfTheEstimates) {
  const control::JointControlParams p = ShippedCondition("one", 0);
  const double err = 0.3, v_eps = p.friction_v_eps_rad_s;
  std::vector<double> velocities;
  const std::vector<LoopPoint> grid = family_grid(p, FamilyRange{60.0, err});
  for (const LoopPoint& at : grid) {
    if (at.carried_inertia_ratio == 0.0) velocities.push_back(at.velocity_rad_s);
  }
  std::sort(velocities.begin(), velocities.end());
  velocities.erase(std::unique(velocities.begin(), velocities.end()), velocities.end());
  // Both sides of the stiction zone and fast motion.
  ASSERT_EQ(velocities.front(), 0.0);
  EXPECT_LT(velocities[1], v_eps);
  EXPECT_GE(velocities.back(), 1.0);
  for (double w : velocities) {
    double lo = 1e300, hi = -1e300;
    for (int corner = 0; corner < 16; ++corner) {
      const auto k = [&](int bit) { return (corner >> bit & 1) ? 1.0 + err : 1.0 - err; };
      const control::FrictionEstimate est{k(0) * p.bf_hat_nms_per_rad, k(1) * p.fc_hat_nm,
                                          k(2) * p.fs_hat_nm, k(3) * p.ftau_hat_s2_per_rad2};
      const double d = 1e-3 * v_eps;
      const auto f = [&](double v) {
        return control::friction_feedforward(est, v, v, v_eps).f_hat;
      };
      const double slope = (f(w + d) - f(w - d)) / (2 * d);
      lo = std::min(lo, slope);
      hi = std::max(hi, slope);
    }
    std::vector<double> c;
    for (const LoopPoint& at : grid) {
      if (at.carried_inertia_ratio == 60.0 && at.velocity_rad_s == w)
        c.push_back(at.friction_slope_nms);
    }
    std::sort(c.begin(), c.end());
    ASSERT_EQ(c.size(), 3u) << "w " << w;
    const double tol = 1e-4 * std::max(1.0, std::fabs(hi));  // the difference quotient's error
    EXPECT_NEAR(c[0], lo, tol) << "w " << w;
    EXPECT_NEAR(c[1], 0.5 * (lo + hi), tol) << "w " << w;
    EXPECT_NEAR(c[2], hi, tol) << "w " << w;
  }
}

// The guard's second refusal, at the damping bound: a direct share of 0.85
// keeps every mode decaying (spectral radius 0.99935) but leaves one damped
// 0.027 < 0.05, and is refused for that; 0.8 (0.057) passes. Both sides of
// the bound, through the function the loader calls.
TEST(MarginGuard, RefusesGainsTooLightlyDampedAndOnlyThose) {
  control::JointControlParams p = ShippedCondition("one", 0);
  p.torque_fb_direct_share = 0.85;
  const WorstCase light = worst_case(p, FamilyRange{}, LawVariant::kFirmware);
  ASSERT_LE(light.spectral_radius, kMaxSpectralRadius) << "stable: not the first refusal";
  ASSERT_LT(light.min_damping, kMinDamping);
  const std::string e = config::validate_joint_control(p);
  EXPECT_NE(e.find("too lightly damped"), std::string::npos) << e;
  EXPECT_NE(e.find("< 0.05"), std::string::npos) << e;
  EXPECT_EQ(config::validate_joint_control(p, false), "") << "the firmware's own rules pass it";
  p.torque_fb_direct_share = 0.8;
  const WorstCase ok = worst_case(p, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_GE(ok.min_damping, kMinDamping);
  EXPECT_LT(ok.min_damping, 0.06) << "near the bound";
  EXPECT_EQ(config::validate_joint_control(p), "");
}

// The end of the range matters: with the 3 Hz low-pass the loop keeps 0.05
// of damping up to 50 Im gamma^2 and loses it on the heaviest arms; the
// check over 0..60 refuses it.
TEST(MarginGuard, TheHeaviestArmsOfTheRangeAreChecked) {
  control::JointControlParams p = ShippedCondition("one", 0);
  p.torque_fb_lowpass_hz = 3.0;
  EXPECT_GE(worst_case(p, FamilyRange{50.0, 0.3}, LawVariant::kFirmware).min_damping, kMinDamping);
  const WorstCase wc = worst_case(p, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_LT(wc.min_damping, kMinDamping);
  EXPECT_GT(wc.at_damping.carried_inertia_ratio, 50.0);
  EXPECT_NE(config::validate_joint_control(p).find("too lightly damped"), std::string::npos);
}
}  // namespace
}  // namespace mrm::analysis
