// SPDX-License-Identifier: Apache-2.0
// AdrcController, BaselineController and ControllerSlot: limits, saturation
// report, NaN handling, and the merged law's torque (docs/control-law.md step 6)
// computed by hand, term by term, with explicit formulas in the test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <typeinfo>

#include "firmware/control/adrc_controller.h"
#include "firmware/control/baseline_controller.h"
#include "firmware/control/controller_slot.h"
#include "firmware/control/trajectory.h"
#include "sim_bus/plant.h"

namespace mrm::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Independent scalar helpers of the test (not the firmware's).
double Sat(double x) { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }
double Alpha(double fc, double h) { return 1.0 - std::exp(-2.0 * kPi * fc * h); }

const ControllerKind kKinds[3] = {ControllerKind::kAdrc, ControllerKind::kBaselineSgn,
                                  ControllerKind::kBaselineSat};

void ExpectFiniteOutput(const ControlOutput& o, double tau_max) {
  EXPECT_TRUE(o.finite);
  for (double x : {o.tau_command_nm, o.tau_applied_nm, o.e, o.edot, o.s, o.velocity, o.x1, o.x2,
                   o.x3, o.f_hat}) {
    EXPECT_TRUE(std::isfinite(x));
  }
  EXPECT_LE(std::fabs(o.tau_applied_nm), tau_max);
}

// ---------------------------------------------------------------------------
// The merged law by hand.

// Step 1 from reset(m0 = {0.01005, 0.2}, r0 = {0, 0.05, 0}) to
// m1 = {0.0101, 0.3}, r1 = {5e-5, 0.05, 0.1}, default Table 1 estimates.
struct HandStep1 {
  double v, e, edot, g, gp, s, a_d, strib, f_hat, tau_fb;
  double Y[4];
};

HandStep1 Step1ByHand(const JointControlParams& p) {
  HandStep1 k;
  const double h = 1e-3, eta = 5.0, beta = 1.2, kk = 1.2, r = 0.6;
  const double alpha = Alpha(150.0, h);
  // The filter is reset at q0 moving at qd0: its last angle is q0 - qd0 h.
  k.v = 0.05 + alpha * ((0.0101 - (0.01005 - 0.05 * h)) / h - 0.05);
  k.e = 0.0101 - 5e-5;  // > delta: power law
  k.edot = k.v - 0.05;
  k.g = std::pow(k.e, r);
  k.gp = r * std::pow(k.e, r - 1.0);
  k.s = k.edot + eta * k.e + beta * k.g;
  k.a_d = 0.1 - eta * k.edot - beta * k.gp * k.edot - kk * k.s - k.e;
  k.strib = std::exp(-20.0 * 0.05 * 0.05);  // sigma = sat(0.05 / 3e-3) = 1
  k.f_hat = 12e-3 * k.v + 30e-3 + 40e-3 * k.strib;
  // Split torque feedback: 0.7 of the sample directly, 0.3 through the 1.5 Hz
  // low-pass that starts at the reset sample 0.2 / 100.
  const double lp = 0.2 / 100.0 + Alpha(1.5, h) * (0.3 / 100.0 - 0.2 / 100.0);
  k.tau_fb = 0.7 * 0.3 / 100.0 + 0.3 * lp;
  k.Y[0] = k.v;
  k.Y[1] = 1.0;
  k.Y[2] = k.strib;
  k.Y[3] = -40e-3 * 0.05 * 0.05 * k.strib;
  (void)p;
  return k;
}

TEST(AdrcByHand, FirstStepWithRobustAdaptiveAndEsoZeroed) {
  JointControlParams p;
  p.adapt_gain = 0.0;
  p.rho_f_nm = 0.0;
  p.rho_n_nm = 0.0;
  p.eso_omega0_rad_s = 1.0;
  p.torque_fb_start_s = 0.0;  // the split torque feedback from the first step
  AdrcController c(p);
  c.reset({0.01005, 0.2}, {0.0, 0.05, 0.0});
  const ControlOutput o = c.hrt_step({0.0101, 0.3}, {5e-5, 0.05, 0.1});
  const HandStep1 k = Step1ByHand(p);
  // tau_c = tau_f/gamma + f_hat + J (a_d - x3), x3 = 0 after reset, J = 1.2e-3.
  const double tau = k.tau_fb + k.f_hat + 1.2e-5 * 100.0 * (k.a_d - 0.0);
  EXPECT_NEAR(o.velocity, k.v, 1e-12);
  EXPECT_NEAR(o.e, k.e, 1e-15);
  EXPECT_NEAR(o.edot, k.edot, 1e-12);
  EXPECT_NEAR(o.s, k.s, 1e-12);
  EXPECT_NEAR(o.f_hat, k.f_hat, 1e-14);
  EXPECT_NEAR(o.tau_command_nm, tau, 1e-13);
  EXPECT_EQ(o.tau_applied_nm, o.tau_command_nm);
  EXPECT_EQ(o.saturation_dir, 0);
  EXPECT_TRUE(o.finite);
  // Rough magnitudes, so a sign slip in the hand formula would show too.
  EXPECT_NEAR(k.s, 0.157, 0.01);
  EXPECT_NEAR(tau, 0.0727, 0.002);
}

TEST(AdrcByHand, TwoStepsWithEveryTermOn) {
  JointControlParams p;       // Table 1 / note defaults
  p.adapt_gain = 1.0;         // large, so theta after one step is visible
  p.eso_ramp_s = 0.0;         // full bandwidth from the first step
  p.torque_fb_start_s = 0.0;  // the split torque feedback from the first step
  AdrcController c(p);
  c.reset({0.01005, 0.2}, {0.0, 0.05, 0.0});
  const ControlOutput o1 = c.hrt_step({0.0101, 0.3}, {5e-5, 0.05, 0.1});

  const double h = 1e-3, J = 1.2e-3, b0 = 1.0 / J, w0 = 400.0;
  const double rho_f = 3e-3, eps_f = 0.02, rho_n = 2.5e-3, eps_n = 0.02;
  // Step 1: theta = 0, x3 = 0.
  const HandStep1 k = Step1ByHand(p);
  const double u_u1 = -rho_f * Sat(k.s / eps_f);
  double y_upv1 = 0.0;
  for (int n = 0; n < 4; ++n) y_upv1 += k.Y[n] * (-rho_n * Sat(k.Y[n] * k.s / eps_n));
  const double tau1 = k.tau_fb + k.f_hat + J * k.a_d + u_u1 + y_upv1;
  EXPECT_NEAR(o1.tau_command_nm, tau1, 1e-13);
  EXPECT_EQ(o1.saturation_dir, 0);
  // Hand check that the layers are mixed: u_u and entries 1, 2 saturated, 0 and 3 not.
  EXPECT_GT(k.s / eps_f, 1.0);
  EXPECT_LT(std::fabs(k.Y[0] * k.s / eps_n), 1.0);
  // Adaptation: |s| > dead zone, bounds far away: theta = -h K Y^T s.
  double theta[4];
  for (int n = 0; n < 4; ++n) theta[n] = -h * 1.0 * k.Y[n] * k.s;
  for (int n = 0; n < 4; ++n) EXPECT_NEAR(c.adaptation().theta()[n], theta[n], 1e-16) << n;
  // ESO from [q0, qd0, 0]: first the sensor-synchronous correction of the
  // reset step's assumed sensor torque (0.2 -> 0.3 Nm link side), then the
  // step with u_e = b0 (tau_a - tau_f/gamma - f_hat), the WHOLE sensed torque.
  const double inn = 0.0101 - 0.01005;
  const double u_e = b0 * (tau1 - 0.3 / 100.0 - k.f_hat);
  const double x2c = 0.05 - h * b0 * (0.3 / 100.0 - 0.2 / 100.0);
  const double x1 = 0.01005 + h * (x2c + 3.0 * w0 * inn);
  const double x2 = x2c + h * (0.0 + u_e + 3.0 * w0 * w0 * inn);
  const double x3 = h * w0 * w0 * w0 * inn;
  EXPECT_NEAR(o1.x1, x1, 1e-15);
  EXPECT_NEAR(o1.x2, x2, 1e-12);
  EXPECT_NEAR(o1.x3, x3, 1e-9);
  EXPECT_NEAR(x3, 3.2, 1e-9);

  // Step 2.
  const ControlOutput o2 = c.hrt_step({0.0102, 0.35}, {1e-4, 0.05, 0.1});
  const double alpha = Alpha(150.0, h);
  const double v = k.v + alpha * ((0.0102 - 0.0101) / h - k.v);
  const double e = 0.0102 - 1e-4, edot = v - 0.05;
  const double g = std::pow(e, 0.6), gp = 0.6 * std::pow(e, -0.4);
  const double s = edot + 5.0 * e + 1.2 * g;
  const double a_d = 0.1 - 5.0 * edot - 1.2 * gp * edot - 1.2 * s - e;
  const double strib = std::exp(-20.0 * 0.05 * 0.05);
  const double f_hat = 12e-3 * v + 30e-3 + 40e-3 * strib;
  const double Y[4] = {v, 1.0, strib, -40e-3 * 0.05 * 0.05 * strib};
  double y_theta_upv = 0.0;
  for (int n = 0; n < 4; ++n) {
    y_theta_upv += Y[n] * (theta[n] - rho_n * Sat(Y[n] * s / eps_n));
  }
  const double lp1 = 0.2 / 100.0 + Alpha(1.5, h) * (0.3 / 100.0 - 0.2 / 100.0);
  const double lp2 = lp1 + Alpha(1.5, h) * (0.35 / 100.0 - lp1);
  const double tau_fb2 = 0.7 * 0.35 / 100.0 + 0.3 * lp2;
  const double tau2 = tau_fb2 + f_hat + J * (a_d - x3) - rho_f * Sat(s / eps_f) + y_theta_upv;
  EXPECT_NEAR(o2.velocity, v, 1e-12);
  EXPECT_NEAR(o2.s, s, 1e-12);
  EXPECT_NEAR(o2.tau_command_nm, tau2, 1e-12);
  EXPECT_EQ(o2.tau_applied_nm, o2.tau_command_nm);
}

TEST(AdrcByHand, EsoBandwidthRampStartsAtOneFifth) {
  JointControlParams p;  // eso_ramp_s = 0.2: w0 starts at 0.2 * 400 = 80
  AdrcController c(p);
  c.reset({0.0, 0.0}, {0.0, 0.0, 0.0});
  c.hrt_step({1e-4, 0.0}, {0.0, 0.0, 0.0});
  EXPECT_NEAR(c.eso().x3(), 1e-3 * 80.0 * 80.0 * 80.0 * 1e-4, 1e-14);
  EXPECT_NEAR(c.eso().x1(), 1e-3 * 3.0 * 80.0 * 1e-4, 1e-18);
}

// For torque_fb_start_s after start the sensed torque is fed back whole.
TEST(AdrcByHand, TorqueFeedbackIsWholeDuringTheStart) {
  JointControlParams p;  // torque_fb_start_s = 0.3
  p.rho_f_nm = p.rho_n_nm = p.adapt_gain = 0.0;
  p.eso_omega0_rad_s = 1.0;
  AdrcController whole(p);
  p.torque_fb_start_s = 0.0;
  AdrcController split(p);
  for (AdrcController* c : {&whole, &split}) c->reset({0.0, 0.2}, {0.0, 0.0, 0.0});
  const ControlOutput a = whole.hrt_step({0.0, 0.3}, {0.0, 0.0, 0.0});
  const ControlOutput b = split.hrt_step({0.0, 0.3}, {0.0, 0.0, 0.0});
  // Same law but for the torque feedback: 0.3/100 whole against the split.
  const double lp = 0.2 / 100.0 + Alpha(1.5, 1e-3) * (0.3 / 100.0 - 0.2 / 100.0);
  EXPECT_NEAR(a.tau_command_nm - b.tau_command_nm, 0.3 / 100.0 - (0.7 * 0.3 / 100.0 + 0.3 * lp),
              1e-15);
}

TEST(AdrcByHand, VelocitySourceEsoUsesPreviousX2) {
  JointControlParams p;
  p.velocity_source = VelocitySource::kEsoX2;
  AdrcController c(p);
  c.reset({0.01, 0.0}, {0.0, 0.05, 0.0});
  const ControlOutput o1 = c.hrt_step({0.0101, 0.0}, {0.0, 0.05, 0.0});
  EXPECT_DOUBLE_EQ(o1.velocity, 0.05);  // x2 after reset = qd0
  const ControlOutput o2 = c.hrt_step({0.0102, 0.0}, {0.0, 0.05, 0.0});
  EXPECT_DOUBLE_EQ(o2.velocity, o1.x2);
}

// A lost sample: on a joint moving exactly along a ramp, the step
// after a gap the law coasted over reads the true velocity and the ESO stays
// on the ramp, as in a run without the gap; the same step without hrt_coast()
// reads the difference over two periods as one (the velocity error the fault
// matrix measured at 1 % loss).
TEST(Coast, StepAfterAGapReadsTheTrueVelocity) {
  const JointControlParams p;
  const double h = p.period_s, v = 0.4;
  for (ControllerKind kind : kKinds) {
    ControllerSlot full(p, kind), coasted(p, kind), not_told(p, kind);
    auto ramp = [&](int k) { return JointReference{v * k * h, v, 0.0}; };
    for (ControllerSlot* c : {&full, &coasted, &not_told}) c->get().reset({0.0, 0.0}, ramp(0));
    ControlOutput of, oc, on;
    for (int k = 1; k <= 40; ++k) {
      const JointMeasurement m{v * k * h, 0.0};
      of = full.get().hrt_step(m, ramp(k));
      if (k == 20) continue;  // coasted and not_told lose this sample
      if (k == 21) coasted.get().hrt_coast(1);
      oc = coasted.get().hrt_step(m, ramp(k));
      on = not_told.get().hrt_step(m, ramp(k));
      if (k == 21) {
        // The uninterrupted run's velocity (v, but for what is left of the
        // start: the first difference after reset spans the reset sample).
        EXPECT_NEAR(oc.velocity, of.velocity, 1e-9) << to_string(kind);
        EXPECT_NEAR(oc.velocity, v, 1e-8) << to_string(kind);
        EXPECT_GT(on.velocity, 1.5 * v) << to_string(kind);  // 2v through the filter
      }
    }
    EXPECT_NEAR(oc.velocity, of.velocity, 1e-9) << to_string(kind);
    if (kind == ControllerKind::kAdrc) {
      // The ESO predicted over the gap: its velocity and position stay with
      // the uninterrupted run's.
      EXPECT_NEAR(oc.x2, of.x2, 1e-3 * v);
      EXPECT_NEAR(oc.x1, of.x1, 1e-6);
    }
  }
}

TEST(BaselineByHand, FirstStepSgnAndSat) {
  // tau = tau_f/gamma + f_hat + J (qdd - 2 lambda edot - lambda^2 e) + u_u
  //       + Y (theta + u_pv) - rho_h sw(r), r = edot + lambda e, theta = 0.
  JointControlParams p;
  const double h = 1e-3, J = 1.2e-3, lambda = 5.0;
  const double v = 0.05 + Alpha(150.0, h) * ((0.0101 - (0.01005 - 0.05 * h)) / h - 0.05);
  const double e = 0.0101 - 0.0151, edot = v - 0.05, r = edot + lambda * e;
  ASSERT_LT(std::fabs(r), 0.01);  // inside the sat variant's boundary layer
  ASSERT_GT(r, 0.0);
  const double strib = std::exp(-20.0 * 0.0025);
  const double f_hat = 12e-3 * v + 30e-3 + 40e-3 * strib;
  const double Y[4] = {v, 1.0, strib, -40e-3 * 0.0025 * strib};
  double y_upv = 0.0;
  for (int n = 0; n < 4; ++n) y_upv += Y[n] * (-2.5e-3 * Sat(Y[n] * r / 0.02));
  const double common = 0.3 / 100.0 + f_hat +
                        J * (0.1 - 2.0 * lambda * edot - lambda * lambda * e) -
                        3e-3 * Sat(r / 0.02) + y_upv;
  for (bool use_sat : {false, true}) {
    BaselineController c(p, use_sat);
    c.reset({0.01005, 0.2}, {0.0, 0.05, 0.0});
    const ControlOutput o = c.hrt_step({0.0101, 0.3}, {0.0151, 0.05, 0.1});
    const double sw = use_sat ? r / 0.01 : 1.0;
    EXPECT_NEAR(o.s, r, 1e-12);
    EXPECT_NEAR(o.f_hat, f_hat, 1e-14);
    EXPECT_NEAR(o.tau_command_nm, common - 10e-3 * sw, 1e-13) << use_sat;
    EXPECT_EQ(o.x1, 0.0);
    EXPECT_EQ(o.x3, 0.0);
    EXPECT_TRUE(o.finite);
  }
}

// ---------------------------------------------------------------------------
// Limits, saturation report and NaN handling, for every controller kind.

TEST(ControllerSlot, HoldsEachKind) {
  const JointControlParams p;
  ControllerSlot adrc(p, ControllerKind::kAdrc);
  ControllerSlot sgn(p, ControllerKind::kBaselineSgn);
  ControllerSlot sat(p, ControllerKind::kBaselineSat);
  EXPECT_EQ(adrc.kind(), ControllerKind::kAdrc);
  // Named references: typeid of a call expression is a clang warning (side effects).
  const JointController &held_adrc = adrc.get(), &held_sgn = sgn.get(), &held_sat = sat.get();
  EXPECT_EQ(typeid(held_adrc), typeid(AdrcController));
  EXPECT_EQ(typeid(held_sgn), typeid(BaselineController));
  EXPECT_EQ(typeid(held_sat), typeid(BaselineController));
  // sgn and sat variants differ inside the boundary layer (r = 5e-3 here).
  for (ControllerSlot* s : {&sgn, &sat}) s->get().reset({0.0, 0.0}, {0.0, 0.0, 0.0});
  // q = 0 at rest, q_d = -1e-3: e = 1e-3, edot = 0, r = lambda e = 5e-3,
  // sat(r / 0.01) = 0.5 against sgn(r) = 1: the commands differ by rho_h / 2.
  const double a = sgn.get().hrt_step({0.0, 0.0}, {-1e-3, 0.0, 0.0}).tau_command_nm;
  const double b = sat.get().hrt_step({0.0, 0.0}, {-1e-3, 0.0, 0.0}).tau_command_nm;
  EXPECT_NEAR(a - b, -10e-3 * (1.0 - 0.5), 1e-12);
}

TEST(ControllerSlot, NamesRoundTrip) {
  for (ControllerKind k : kKinds) {
    ControllerKind parsed = ControllerKind::kAdrc;
    ASSERT_TRUE(parse_controller_kind(to_string(k), &parsed));
    EXPECT_EQ(parsed, k);
  }
  ControllerKind unchanged = ControllerKind::kBaselineSat;
  EXPECT_FALSE(parse_controller_kind("pid", &unchanged));
  EXPECT_EQ(unchanged, ControllerKind::kBaselineSat);
}

// The slot's controller, reset at rest: at zero, no motion, no load.
JointController& AtRest(ControllerSlot* slot) {
  JointController& c = slot->get();
  c.reset({0.0, 0.0}, {0.0, 0.0, 0.0});
  return c;
}

TEST(Controllers, SaturateAndReportDirection) {
  const JointControlParams p;
  for (ControllerKind kind : kKinds) {
    ControllerSlot slot(p, kind);
    JointController& c = AtRest(&slot);
    // 100 Nm on the link reflects 1 Nm to the motor: beyond tau_max = 0.5.
    ControlOutput o = c.hrt_step({0.0, 100.0}, {0.0, 0.0, 0.0});
    ExpectFiniteOutput(o, p.tau_max_nm);
    EXPECT_GT(o.tau_command_nm, 0.5) << to_string(kind);
    EXPECT_EQ(o.tau_applied_nm, 0.5);
    EXPECT_EQ(o.saturation_dir, 1);
    o = c.hrt_step({0.0, -100.0}, {0.0, 0.0, 0.0});
    EXPECT_LT(o.tau_command_nm, -0.5);
    EXPECT_EQ(o.tau_applied_nm, -0.5);
    EXPECT_EQ(o.saturation_dir, -1);
    o = c.hrt_step({0.0, 1.0}, {0.0, 0.0, 0.0});
    EXPECT_EQ(o.saturation_dir, 0);
    EXPECT_EQ(o.tau_applied_nm, o.tau_command_nm);
  }
}

TEST(Controllers, AdaptationFrozenWhileSaturated) {
  // Held at +tau_max by a large sensed torque with the joint lagging behind
  // (s < 0 pushes the command up): theta must not move. The observer is slowed
  // down: it would otherwise learn the (unphysical) constant torque as a
  // disturbance and pull the command back to the limit.
  JointControlParams p;
  p.eso_omega0_rad_s = 1.0;
  AdrcController c(p);
  c.reset({0.0, 0.0}, {0.0, 0.0, 0.0});
  for (int i = 0; i < 10000; ++i) {
    const ControlOutput o = c.hrt_step({0.0, 100.0}, {0.05, 0.1, 0.0});
    ASSERT_EQ(o.saturation_dir, 1);
    ASSERT_LT(o.s, 0.0);
  }
  EXPECT_TRUE(c.adaptation().theta().isZero(0.0));
}

TEST(Controllers, NanMeasurementNeverReachesTheWire) {
  const JointControlParams p;
  const JointMeasurement bad_m[3] = {{kNan, 0.0}, {0.0, kNan}, {kInf, 0.0}};
  const JointReference bad_r[3] = {{kNan, 0.0, 0.0}, {0.0, kInf, 0.0}, {0.0, 0.0, kNan}};
  for (ControllerKind kind : kKinds) {
    for (int i = 0; i < 6; ++i) {
      ControllerSlot slot(p, kind);
      JointController& c = AtRest(&slot);
      c.hrt_step({1e-5, 0.1}, {0.0, 0.0, 0.0});
      const ControlOutput o =
          (i < 3) ? c.hrt_step(bad_m[i], {0.0, 0.0, 0.0}) : c.hrt_step({2e-5, 0.1}, bad_r[i - 3]);
      EXPECT_FALSE(o.finite) << to_string(kind) << " case " << i;
      EXPECT_EQ(o.tau_applied_nm, 0.0) << to_string(kind) << " case " << i;
      EXPECT_EQ(o.tau_command_nm, 0.0);
      EXPECT_EQ(o.saturation_dir, 0);
    }
  }
}

// FIRMWARE BUG (disabled until fixed): a single NaN encoder sample poisons the
// velocity filter for good. step() calls vel_.update(m.q_rad) before the
// finiteness check, so q_prev_ and v_ become NaN; the next raw difference is
// (q - NaN) / h = NaN and v_ += alpha (NaN - NaN) stays NaN forever, despite the
// comment "command nothing, keep states". The joint then outputs finite == false
// and zero torque until reset(). Fix: check the inputs before any state update
// (both AdrcController::step and BaselineController::step):
//   const double in[5] = {m.q_rad, m.tau_sensor_nm, r.q, r.qd, r.qdd};
//   if (!all_finite(in, 5)) { out.finite = false; return out; }
TEST(Controllers, RecoverAfterOneNanEncoderSample) {
  const JointControlParams p;
  for (ControllerKind kind : kKinds) {
    ControllerSlot slot(p, kind);
    JointController& c = AtRest(&slot);
    c.hrt_step({1e-5, 0.1}, {0.0, 0.0, 0.0});
    EXPECT_FALSE(c.hrt_step({kNan, 0.1}, {0.0, 0.0, 0.0}).finite);
    ControlOutput o;
    for (int k = 0; k < 10; ++k) o = c.hrt_step({2e-5, 0.1}, {0.0, 0.0, 0.0});
    EXPECT_TRUE(o.finite) << to_string(kind);
    EXPECT_TRUE(std::isfinite(o.velocity)) << to_string(kind);
    EXPECT_NE(o.tau_applied_nm, 0.0) << to_string(kind);
  }
}

// FIRMWARE INCONSISTENCY (disabled until fixed): ControlOutput documents
// "finite == false: a NaN/inf appeared; the output is 0", but when the ESO
// state overflows in AdrcController::step (after tau_a is computed), step()
// returns finite == false together with the non-zero tau_applied_nm (here
// +0.5 Nm, clipped from a ~1e301 command). eso_omega0_rad_s = 1e4 is inside
// the parameter table's range; at h = 1 ms (w0 h = 10) the observer diverges
// in about 300 steps. Fix: at the end of AdrcController::step,
//   out.finite = all_finite(state, 3);
//   if (!out.finite) { out.tau_command_nm = 0.0; out.tau_applied_nm = 0.0;
//                      out.saturation_dir = 0; }
TEST(Controllers, NonFiniteEsoStateZeroesTheOutput) {
  JointControlParams p;
  p.eso_omega0_rad_s = 1e4;
  p.eso_ramp_s = 0.0;
  AdrcController c(p);
  c.reset({0.0, 0.0}, {0.0, 0.0, 0.0});
  int first_bad = -1;
  ControlOutput bad;
  for (int k = 0; k < 2000 && first_bad < 0; ++k) {
    const ControlOutput o = c.hrt_step({1e-5 * std::sin(0.01 * k), 0.0}, {0.0, 0.0, 0.0});
    if (!o.finite) {
      first_bad = k;
      bad = o;
    }
  }
  ASSERT_GE(first_bad, 0);
  EXPECT_EQ(bad.tau_applied_nm, 0.0) << "step " << first_bad;
  EXPECT_EQ(bad.tau_command_nm, 0.0);
}

// ---------------------------------------------------------------------------
// Closed loop on the simulated 2-joint bench (rigid sensor, no noise, no human
// contact): every output finite and within the limit, and the ADRC law tracks
// the paper's trajectory.

struct LoopResult {
  double max_abs_e_after_1s[2] = {0.0, 0.0};
  bool all_finite = true;
  double max_abs_tau = 0.0;
  double max_abs_command = 0.0;  // before the torque limit
  int saturated_steps = 0;
};

LoopResult RunClosedLoop(ControllerKind kind, double duration) {
  const double h = 1e-3;
  sim::PlantParams pp;  // n = 2, 10 RK4 substeps
  pp.joints[0].link_mass_kg = 2.0;
  pp.joints[0].link_com_m = 0.14;
  pp.joints[0].link_inertia_kgm2 = 0.012;
  pp.joints[1].link_mass_kg = 1.2;
  pp.joints[1].link_inertia_kgm2 = 0.007;
  sim::Plant plant(pp);
  SineTrajectory traj[2];
  const SineTerm t1[2] = {{0.3, kPi / 20.0, 0.0}, {kPi / 18.0, kPi / 10.0, 0.0}};
  const SineTerm t2[1] = {{0.2, kPi / 15.0, 0.0}};
  traj[0].set(t1, 2, 1.0);
  traj[1].set(t2, 1, 1.0);
  const JointControlParams p;
  ControllerSlot slot0(p, kind), slot1(p, kind);
  JointController* c[2] = {&slot0.get(), &slot1.get()};
  sim::VecN q0(2), qd0(2), tau(2);
  for (int i = 0; i < 2; ++i) {
    const JointReference r = traj[i].evaluate(0.0);
    q0[i] = r.q;
    qd0[i] = r.qd;
  }
  plant.reset(q0, qd0);
  tau.setZero();
  auto no_contact = [](double, int) { return 0.0; };
  plant.resample_sensor(tau, sim::VecN::Zero(2));
  for (int i = 0; i < 2; ++i) {
    c[i]->reset({q0[i], plant.sensor_torque()[i]}, traj[i].evaluate(0.0));
  }
  LoopResult res;
  const int n = static_cast<int>(duration / h);
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    for (int i = 0; i < 2; ++i) {
      const JointReference r = traj[i].evaluate(t);
      const ControlOutput o = c[i]->hrt_step({plant.state().q[i], plant.sensor_torque()[i]}, r);
      res.all_finite = res.all_finite && o.finite && std::isfinite(o.tau_applied_nm);
      res.max_abs_tau = std::fmax(res.max_abs_tau, std::fabs(o.tau_applied_nm));
      res.max_abs_command = std::fmax(res.max_abs_command, std::fabs(o.tau_command_nm));
      res.saturated_steps += o.saturation_dir != 0;
      tau[i] = o.tau_applied_nm;
      if (t >= 1.0) {
        res.max_abs_e_after_1s[i] =
            std::fmax(res.max_abs_e_after_1s[i], std::fabs(plant.state().q[i] - r.q));
      }
    }
    plant.advance(tau, h, t, no_contact);
  }
  return res;
}

TEST(ClosedLoop, AllKindsFiniteAndWithinTorqueLimit) {
  for (ControllerKind kind : kKinds) {
    const LoopResult r = RunClosedLoop(kind, 3.0);
    EXPECT_TRUE(r.all_finite) << to_string(kind);
    EXPECT_LE(r.max_abs_tau, 0.5) << to_string(kind);
    // The applied torque is clipped to the limit by construction; the law's
    // own command must stay well inside it on this benign run: measured
    // 0.170 (adrc), 0.180 (baseline-sgn), 0.177 Nm (baseline-sat), never
    // clipped. Deterministic (no noise, no contact): the bounds leave room
    // for a changed law, not for one that saturates or tracks 3x worse.
    EXPECT_EQ(r.saturated_steps, 0) << to_string(kind);
    EXPECT_LT(r.max_abs_command, 0.2) << to_string(kind);
    // Measured max |e| after 1 s: adrc 3.9e-6 / 1.2e-6 rad, baselines
    // 6.9e-4 / 2.2e-4 (sgn) and 4.9e-4 / 1.5e-4 (sat).
    const double e_bound = kind == ControllerKind::kAdrc ? 1e-5 : 2e-3;
    for (int i = 0; i < 2; ++i) {
      EXPECT_LT(r.max_abs_e_after_1s[i], e_bound) << to_string(kind) << " joint " << i;
    }
    std::printf(
        "%-13s max|e| after 1 s: %.3g %.3g rad, max|tau| %.3g Nm, command %.4g Nm, %d saturated\n",
        to_string(kind), r.max_abs_e_after_1s[0], r.max_abs_e_after_1s[1], r.max_abs_tau,
        r.max_abs_command, r.saturated_steps);
  }
}

TEST(ClosedLoop, AdrcTracksPaperTrajectoryBetterThanBaseline) {
  // Noise-free, no contact: the ADRC law stays at the micro-radian level
  // (about 1.4e-6 rad measured), the sat baseline near 5e-4 rad.
  const LoopResult adrc = RunClosedLoop(ControllerKind::kAdrc, 5.0);
  const LoopResult base = RunClosedLoop(ControllerKind::kBaselineSat, 5.0);
  EXPECT_TRUE(adrc.all_finite);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(adrc.max_abs_e_after_1s[i], 5e-5) << i;
    EXPECT_LT(10.0 * adrc.max_abs_e_after_1s[i], base.max_abs_e_after_1s[i]) << i;
  }
}

}  // namespace
}  // namespace mrm::control
