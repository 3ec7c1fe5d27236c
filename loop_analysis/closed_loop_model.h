// SPDX-License-Identifier: Apache-2.0
// The linearised discrete-time closed loop of ONE joint: the ADRC law of
// firmware/control/adrc_controller.cc (velocity filter, TSM in its linear
// zone, robust terms inside their boundary layers, split torque feedback,
// sensor-synchronous ESO) around a plant that has the motor/link inertia
// split of a modular joint: the rotor Jm = Im gamma^2 (link side) behind a
// rigid torque sensor that carries a link inertia M, and a local friction
// slope c (motor side, per link rad/s). Exact zero-order-hold plant, one
// sample of sensor delay as on the bus. docs/loop-analysis.md derives it and
// shows what it says; tests/loop_analysis/loop_model_test.cc checks it against the
// firmware itself.
//
// Not on the real-time path: analysis and validation only (it allocates).
#pragma once

#include <Eigen/Core>
#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "firmware/control/joint_params.h"

namespace mrm::analysis {

// Where the loop is linearised.
struct LoopPoint {
  double carried_inertia_ratio = 1.0;  // M / (Im gamma^2)
  double friction_slope_nms = 0.013;   // d friction / d velocity, motor side [Nm s/rad]
  double velocity_rad_s = 0.1;         // desired velocity w (sets the regressor Y)
  double friction_scale = 1.0;         // the law's applied friction scale (control-law.md step 9)
};

// Which law: the one the firmware runs, or the paper's structure as this
// project first implemented it (tau_s/gamma fed back whole, ESO fed the stale
// sample), kept to show what the redesign changed.
enum class LawVariant { kFirmware, kWholeTorqueFeedback };

// State of the linearised loop (deviations from the operating point).
enum LoopState : int {
  kQ = 0,    // link angle [rad]
  kQdot,     // link velocity [rad/s]
  kTauPrev,  // last applied motor torque [Nm]
  kQPrev,    // velocity filter: last angle
  kVelFilt,  // velocity filter: output
  kX1,       // ESO x1, x2, x3
  kX2,
  kX3,
  kTorqueLp,       // low-pass share of the torque feedback [Nm]
  kTauSensedPrev,  // the sensed torque the ESO assumed last step [Nm]
  kLoopStates
};

using LoopVector = Eigen::Matrix<double, kLoopStates, 1>;
using LoopMatrix = Eigen::Matrix<double, kLoopStates, kLoopStates>;

// One period of the linear loop: x(k+1) = A x(k). `tau_out` (optional) gets
// the applied torque of the period.
LoopVector loop_step(const control::JointControlParams& p, const LoopPoint& at, LawVariant law,
                     const LoopVector& x, double* tau_out = nullptr);
LoopMatrix loop_matrix(const control::JointControlParams& p, const LoopPoint& at, LawVariant law);

struct Spectrum {
  double spectral_radius = 0.0;
  // The least damped oscillatory mode (|z| > 0.3, Im z != 0): damping ratio
  // and frequency of its continuous equivalent s = ln(z)/h. 1 and 0 if none.
  double min_damping = 1.0;
  double min_damping_hz = 0.0;
  std::vector<std::complex<double>> eigenvalues;
};
Spectrum spectrum(const control::JointControlParams& p, const LoopPoint& at, LawVariant law);
// The same of any one-period map A (period h).
Spectrum spectrum_of(const Eigen::MatrixXd& a, double h);

// The law's command (adrc_controller.cc steps 2-6, linear zone) from the
// errors (the operating point's desired motion subtracted), the torque
// feedback and x3; lambda is the law's applied friction scale (step 9).
double law_command(const control::JointControlParams& p, double w, double e, double edot,
                   double tau_fb, double x3, double lambda = 1.0);
// The friction feed-forward's slope in the velocity at desired velocity w.
double feedforward_slope(const control::JointControlParams& p, double w, double lambda);

// The ESO's step (linear_eso.h) on its states x[0..2]: innovation and known input.
inline void eso_next(const double x[3], double innov, double u_e, double w0, double h,
                     double out[3]) {
  out[0] = x[0] + h * (x[1] + 3.0 * w0 * innov);
  out[1] = x[1] + h * (x[2] + u_e + 3.0 * w0 * w0 * innov);
  out[2] = x[2] + h * (w0 * w0 * w0 * innov);
}

// Effective gain of the robust terms inside their boundary layers at the
// desired velocity w: u_u + Y u_pv = -K s, K = rho_f/eps_f + sum rho_n Y_n^2/eps_n.
double robust_gain(const control::JointControlParams& p, double w);

// The range an arm built from this module may put it in: the carried inertia
// from 0 to max_inertia_ratio x Jm; friction slopes from the Stribeck dip to
// the stiction zone, from the module's own estimates off by +-friction_error;
// desired velocities from inside the reversal window to fast motion.
struct FamilyRange {
  double max_inertia_ratio = 60.0;
  double friction_error = 0.3;
};
std::vector<LoopPoint> family_grid(const control::JointControlParams& p, const FamilyRange& r);

// The worst spectrum over a set of points (a family grid).
template <typename Point>
struct WorstOf {
  double spectral_radius = 0.0;
  Point at_radius;
  double min_damping = 1.0, min_damping_hz = 0.0;
  Point at_damping;
};
template <typename Point, typename SpectrumAt>
WorstOf<Point> worst_over(const std::vector<Point>& grid, SpectrumAt spectrum_at) {
  WorstOf<Point> out;
  for (const Point& at : grid) {
    const Spectrum s = spectrum_at(at);
    if (s.spectral_radius > out.spectral_radius) {
      out.spectral_radius = s.spectral_radius;
      out.at_radius = at;
    }
    if (s.min_damping < out.min_damping) {
      out.min_damping = s.min_damping;
      out.min_damping_hz = s.min_damping_hz;
      out.at_damping = at;
    }
  }
  return out;
}
using WorstCase = WorstOf<LoopPoint>;
WorstCase worst_case(const control::JointControlParams& p, const FamilyRange& r, LawVariant law);
// The same over any set of points.
WorstCase worst_case_over(const control::JointControlParams& p, const std::vector<LoopPoint>& grid,
                          LawVariant law);

// The stability margins a gain set must keep over the whole family
// (docs/loop-analysis.md): every mode decays, and no oscillatory mode is
// damped less than kMinDamping.
constexpr double kMaxSpectralRadius = 0.9999;
constexpr double kMinDamping = 0.05;

}  // namespace mrm::analysis
