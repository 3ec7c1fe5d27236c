// SPDX-License-Identifier: Apache-2.0
#include "identify/tuning.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bench_config/family_check.h"

namespace mrm::identify {

namespace {

constexpr double kGridLow = 50.0, kGridHigh = 1000.0, kStepsPerDecade = 24.0;
constexpr double kVelocitySigmas = 2.0;  // the velocity ripple bound, in sigmas

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

std::string margin_fails(const analysis::WorstCase& w) {
  if (w.spectral_radius > analysis::kMaxSpectralRadius)
    return fmt("spectral radius %.5f > %.4f at carried inertia %.3g x Jm", w.spectral_radius,
               analysis::kMaxSpectralRadius, w.at_radius.carried_inertia_ratio);
  if (w.min_damping < analysis::kMinDamping)
    return fmt("damping %.4f < %.2f (%.1f Hz)", w.min_damping, analysis::kMinDamping,
               w.min_damping_hz) +
           fmt(" at carried inertia %.3g x Jm", w.at_damping.carried_inertia_ratio);
  return "";
}

// The worst noise figures over the range's carried inertias at a moving
// velocity (the family grid's points at 0.1 rad/s, every friction slope).
analysis::NoiseGain worst_noise(const control::JointControlParams& p,
                                const analysis::SensorNoise& noise) {
  analysis::NoiseGain worst;
  if (noise.encoder_rms_rad <= 0.0 && noise.torque_rms_nm <= 0.0) return worst;
  for (const analysis::LoopPoint& at : analysis::family_grid(p, analysis::FamilyRange{})) {
    if (at.velocity_rad_s != 0.1) continue;
    const analysis::NoiseGain g = noise_gain(p, at, analysis::LawVariant::kFirmware, noise);
    if (!g.stable) return g;
    worst.torque_rms_nm = std::max(worst.torque_rms_nm, g.torque_rms_nm);
    worst.dtorque_rms_nm = std::max(worst.dtorque_rms_nm, g.dtorque_rms_nm);
    worst.torque_tv_nm_s = std::max(worst.torque_tv_nm_s, g.torque_tv_nm_s);
    worst.velocity_rms_rad_s = std::max(worst.velocity_rms_rad_s, g.velocity_rms_rad_s);
    worst.law_velocity_rms_rad_s = std::max(worst.law_velocity_rms_rad_s, g.law_velocity_rms_rad_s);
  }
  return worst;
}

Conditions with(const Conditions& c, double omega0, double rho_f, double rho_n) {
  Conditions out = c;
  for (auto& [name, joints] : out) {
    for (control::JointControlParams& p : joints) {
      p.eso_omega0_rad_s = omega0;
      p.rho_f_nm = std::max(p.rho_f_nm, rho_f);
      p.rho_n_nm = std::max(p.rho_n_nm, rho_n);
    }
  }
  return out;
}

// One bandwidth's verdict: what fails ("" none) and the worst noise torque
// variation of every joint and condition.
struct AtOmega {
  double omega0 = 0.0, tv = 0.0;
  std::string fails;
  std::vector<JointMargin> margins;
};

AtOmega evaluate(const Conditions& base, const std::vector<JointIdentification>& ids, double w0,
                 double rho_f, double rho_n) {
  AtOmega a;
  a.omega0 = w0;
  a.fails = margins_of(with(base, w0, rho_f, rho_n), ids, &a.margins);
  for (const JointMargin& m : a.margins) a.tv = std::max(a.tv, m.noise.torque_tv_nm_s);
  return a;
}

}  // namespace

std::string margins_of(const Conditions& conditions,
                       const std::vector<JointIdentification>& identified,
                       std::vector<JointMargin>* margins) {
  margins->clear();
  const analysis::FamilyRange range;
  std::string first;
  for (const auto& [name, joints] : conditions) {
    for (size_t i = 0; i < joints.size(); ++i) {
      const control::JointControlParams& p = joints[i];
      JointMargin m{static_cast<int>(i + 1),
                    name,
                    analysis::worst_case(p, range, analysis::LawVariant::kFirmware),
                    {}};
      std::string why = margin_fails(m.worst);
      if (why.empty() && i < identified.size()) {
        m.noise = worst_noise(p, identified[i].noise.noise);
        if (!m.noise.stable) {
          why = "no stationary noise ripple (unstable at a carried inertia of the range)";
        } else if (kVelocitySigmas * m.noise.law_velocity_rms_rad_s > p.friction_v_eps_rad_s) {
          why =
              fmt("the encoder noise's velocity ripple, %.0f x %.3g rad/s rms, exceeds the "
                  "friction sign window friction_v_eps_rad_s %.3g",
                  kVelocitySigmas, m.noise.law_velocity_rms_rad_s, p.friction_v_eps_rad_s);
        }
      }
      if (why.empty()) why = config::validate_joint_control(p, false);
      if (!why.empty() && first.empty())
        first = "condition " + name + ", joint " + std::to_string(i + 1) + ": " + why;
      margins->push_back(m);
    }
  }
  return first;
}

Tuning tune(const Conditions& conditions, const std::vector<JointIdentification>& identified) {
  Tuning t;
  double rho_f = 0.0, rho_n = 0.0;
  for (const JointIdentification& j : identified) {
    const FrictionFit& f = j.friction;
    rho_f = std::max(rho_f, 1.2 * (f.ripple_amplitude.value + f.ripple_amplitude.ci95));
    rho_n = std::max({rho_n, f.fc.ci95, f.fs.ci95});
  }
  // Every bandwidth of a log grid, low to high; the admissible ones keep the
  // margins and the velocity bound.
  std::vector<AtOmega> grid;
  for (double w = kGridLow; w <= kGridHigh * (1.0 + 1e-9);
       w *= std::pow(10.0, 1.0 / kStepsPerDecade)) {
    grid.push_back(evaluate(conditions, identified, w, rho_f, rho_n));
  }
  int best = -1;
  for (size_t i = 0; i < grid.size(); ++i) {
    if (!grid[i].fails.empty()) continue;
    // Ties to the wider (no noise known: the widest that keeps the margins).
    if (best < 0 || grid[i].tv <= grid[static_cast<size_t>(best)].tv) best = static_cast<int>(i);
  }
  if (best < 0) {
    t.error =
        fmt("no ESO bandwidth from %.0f to %.0f rad/s keeps the margins: ", kGridLow, kGridHigh) +
        grid.back().fails;
    return t;
  }
  AtOmega chosen = grid[static_cast<size_t>(best)];
  // The least noise lies between the neighbours: golden section on the
  // admissible ones (the variation is smooth near its minimum).
  const size_t b = static_cast<size_t>(best);
  if (b > 0 && b + 1 < grid.size() && grid[b - 1].fails.empty() && grid[b + 1].fails.empty()) {
    double lo = grid[b - 1].omega0, hi = grid[b + 1].omega0;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int k = 0; k < 12; ++k) {
      const AtOmega a = evaluate(conditions, identified, hi - g * (hi - lo), rho_f, rho_n);
      const AtOmega c = evaluate(conditions, identified, lo + g * (hi - lo), rho_f, rho_n);
      if (a.fails.empty() && a.tv < chosen.tv) chosen = a;
      if (c.fails.empty() && c.tv < chosen.tv) chosen = c;
      if (a.tv < c.tv)
        hi = c.omega0;
      else
        lo = a.omega0;
    }
  }
  t.ok = true;
  t.omega0 = chosen.omega0;
  t.margins = chosen.margins;
  const Conditions c = with(conditions, chosen.omega0, rho_f, rho_n);
  t.rho_f = c.front().second.front().rho_f_nm;
  t.rho_n = c.front().second.front().rho_n_nm;
  for (const AtOmega& a : grid) {
    if (a.omega0 <= chosen.omega0 * (1.0 + 1e-9)) continue;
    t.next_omega0 = a.omega0;
    t.next_fails = a.fails.empty()
                       ? fmt("noise torque variation %.3g Nm/s > %.3g at omega0", a.tv, chosen.tv)
                       : a.fails;
    break;
  }
  return t;
}

}  // namespace mrm::identify
