// SPDX-License-Identifier: Apache-2.0
#include "firmware/module/excitation.h"

#include <cmath>

namespace mrm::module {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr double kUse = 0.8;     // share of each limit the plan uses
constexpr double kFade = 0.5;    // multi-sine fade in / out [s]
constexpr double kSettle = 0.3;  // hold after each move [s]
constexpr double kCover = 2.0;   // [s], see plan()
// Multi-sine frequencies [Hz], not harmonics of each other; Schroeder phases.
constexpr double kHz[4] = {0.9, 1.7, 2.6, 3.7};
}  // namespace

void Excitation::add(Kind kind, double from, double to, double speed, double length) noexcept {
  if (count_ >= kMaxSegments) return;
  seg_[count_++] = Segment{kind, duration_, length, from, to, speed};
  duration_ += length;
}

// A trapezoid (a triangle when the distance is short) at accel_.
void Excitation::move(double from, double to, double speed) noexcept {
  const double d = std::fabs(to - from);
  if (d <= 0.0) return;
  const double v = std::fmin(speed, std::sqrt(d * accel_));
  add(Kind::kMove, from, to, v, 2.0 * v / accel_ + (d - v * v / accel_) / v);
}

void Excitation::plan(const IdentificationParams& p, int joint, int joints) noexcept {
  count_ = 0;
  duration_ = 0.0;
  accel_ = p.sweep_accel_rad_s2;
  const double span = kUse * p.span_rad, vtop = kUse * p.velocity_max_rad_s;
  const int levels = static_cast<int>(p.velocity_levels);
  const double vlo = std::fmin(p.velocity_min_rad_s, vtop);
  for (int l = 0; l < levels; ++l) {
    const double v = vlo * std::pow(vtop / vlo, static_cast<double>(l) / (levels - 1));
    // Long enough to hold v for sweep_hold_s, and for 2 s where that reaches
    // further: the fast sweeps cover the span, so the ripple's period shows
    // and the bias (the even part's constant) separates from it.
    const double d =
        std::fmin(span, std::fmax(0.5 * v * p.sweep_hold_s, v * kCover) + v * v / accel_);
    move(0.0, d, v);
    move(d, -d, v);
    move(-d, 0.0, v);
    add(Kind::kHold, 0.0, 0.0, 0.0, kSettle);
  }
  sweeps_end_ = duration_;
  // Multi-sine amplitudes ~ omega^-1.5, scaled into 40 % of the span and 70 %
  // of the velocity limit.
  double sum_a = 0.0, sum_v = 0.0;
  for (int k = 0; k < 4; ++k) {
    ms_omega_[k] = kTwoPi * kHz[k];
    ms_amp_[k] = std::pow(ms_omega_[k], -1.5);
    ms_phase_[k] = -3.141592653589793 * k * (k + 1) / 4.0;
    sum_a += ms_amp_[k];
    sum_v += ms_amp_[k] * ms_omega_[k];
  }
  const double scale = std::fmin(0.4 * p.span_rad / sum_a, 0.7 * p.velocity_max_rad_s / sum_v);
  for (double& a : ms_amp_) a *= scale;
  const double offsets[3] = {0.0, 0.5 * p.span_rad, -0.5 * p.span_rad};
  const int postures = static_cast<int>(p.postures);
  double at = 0.0;
  for (int k = 0; k < postures; ++k) {
    move(at, offsets[k], 0.5 * vtop);
    at = offsets[k];
    add(Kind::kHold, at, at, 0.0, kSettle);
    for (int j = 0; j < joints; ++j) {
      add(j == joint ? Kind::kMultisine : Kind::kHold, at, at, 0.0, p.multisine_s);
    }
  }
  move(at, 0.0, 0.5 * vtop);
  add(Kind::kHold, 0.0, 0.0, 0.0, kSettle);
}

ExcitationReference Excitation::move_at(const Segment& s, double t) const noexcept {
  const double dir = s.to > s.from ? 1.0 : -1.0;
  const double ta = s.speed / accel_, d = std::fabs(s.to - s.from);
  ExcitationReference r;
  double x, v, a;
  if (t < ta) {
    x = 0.5 * accel_ * t * t, v = accel_ * t, a = accel_;
  } else if (t < s.length - ta) {
    x = 0.5 * s.speed * ta + s.speed * (t - ta), v = s.speed, a = 0.0;
  } else {
    const double u = std::fmax(0.0, s.length - t);
    x = d - 0.5 * accel_ * u * u, v = accel_ * u, a = -accel_;
  }
  r.q = s.from + dir * x;
  r.qd = dir * v;
  r.qdd = dir * a;
  return r;
}

ExcitationReference Excitation::multisine_at(const Segment& s, double t) const noexcept {
  // Window w: sin^2 fade in and out; the reference is w(t) x sum of sines.
  double w = 1.0, wd = 0.0, wdd = 0.0;
  const double edge = t < kFade ? t : (t > s.length - kFade ? s.length - t : kFade);
  if (edge < kFade) {
    const double c = 3.141592653589793 / (2.0 * kFade), sign = t < kFade ? 1.0 : -1.0;
    const double e = std::fmax(0.0, edge);
    w = std::sin(c * e) * std::sin(c * e);
    wd = sign * c * std::sin(2.0 * c * e);
    wdd = 2.0 * c * c * std::cos(2.0 * c * e);
  }
  double y = 0.0, yd = 0.0, ydd = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double ph = ms_omega_[k] * t + ms_phase_[k];
    y += ms_amp_[k] * (std::sin(ph) - std::sin(ms_phase_[k]));
    yd += ms_amp_[k] * ms_omega_[k] * std::cos(ph);
    ydd -= ms_amp_[k] * ms_omega_[k] * ms_omega_[k] * std::sin(ph);
  }
  ExcitationReference r;
  r.q = s.from + w * y;
  r.qd = wd * y + w * yd;
  r.qdd = wdd * y + 2.0 * wd * yd + w * ydd;
  return r;
}

ExcitationReference Excitation::reference(double t) const noexcept {
  ExcitationReference r;
  for (int i = 0; i < count_; ++i) {
    const Segment& s = seg_[i];
    if (t >= s.t0 + s.length && i + 1 < count_) continue;
    const double u = std::fmin(std::fmax(0.0, t - s.t0), s.length);
    if (s.kind == Kind::kMove) return move_at(s, u);
    if (s.kind == Kind::kMultisine) return multisine_at(s, u);
    r.q = s.from;
    return r;
  }
  return r;
}

}  // namespace mrm::module
