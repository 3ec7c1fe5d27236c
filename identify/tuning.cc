// SPDX-License-Identifier: Apache-2.0
#include "identify/tuning.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bench_config/family_check.h"

namespace mrm::identify {

namespace {

using Conditions = std::vector<std::pair<std::string, std::vector<control::JointControlParams>>>;

std::string fails(const analysis::WorstCase& w) {
  char b[160];
  if (w.spectral_radius > analysis::kMaxSpectralRadius) {
    std::snprintf(b, sizeof b, "spectral radius %.5f > %.4f at carried inertia %.3g x Jm",
                  w.spectral_radius, analysis::kMaxSpectralRadius,
                  w.at_radius.carried_inertia_ratio);
    return b;
  }
  if (w.min_damping < analysis::kMinDamping) {
    std::snprintf(b, sizeof b, "damping %.4f < %.2f (%.1f Hz) at carried inertia %.3g x Jm",
                  w.min_damping, analysis::kMinDamping, w.min_damping_hz,
                  w.at_damping.carried_inertia_ratio);
    return b;
  }
  return "";
}

Conditions with(const Conditions& c, double omega0, double rho_f, double rho_n) {
  Conditions out = c;
  for (auto& [name, joints] : out) {
    for (control::JointControlParams& p : joints) {
      if (omega0 > 0) p.eso_omega0_rad_s = omega0;
      if (rho_f >= 0) p.rho_f_nm = rho_f;
      if (rho_n >= 0) p.rho_n_nm = rho_n;
    }
  }
  return out;
}

}  // namespace

std::string margins_of(const Conditions& conditions, std::vector<JointMargin>* margins) {
  margins->clear();
  const analysis::FamilyRange range;
  std::string first;
  for (const auto& [name, joints] : conditions) {
    for (size_t i = 0; i < joints.size(); ++i) {
      JointMargin m{static_cast<int>(i + 1), name,
                    analysis::worst_case(joints[i], range, analysis::LawVariant::kFirmware)};
      std::string why = fails(m.worst);
      if (why.empty()) why = config::validate_joint_control(joints[i], false);
      if (!why.empty() && first.empty())
        first = "condition " + name + ", joint " + std::to_string(i + 1) + ": " + why;
      margins->push_back(m);
    }
  }
  return first;
}

Tuning tune(const Conditions& conditions, const std::vector<JointIdentification>& identified,
            bool search_omega0) {
  Tuning t;
  double rho_f = -1.0, rho_n = -1.0;
  if (!identified.empty()) {
    rho_f = rho_n = 0.0;
    for (const JointIdentification& j : identified) {
      const FrictionFit& f = j.friction;
      rho_f = std::max(rho_f, 1.2 * (f.ripple_amplitude.value + f.ripple_amplitude.ci95));
      rho_n = std::max({rho_n, f.fc.ci95, f.fs.ci95});
    }
    t.rho_f = rho_f;
    t.rho_n = rho_n;
  }
  // omega0 from high to low on a log grid: the first that keeps every margin.
  std::vector<double> grid;
  if (search_omega0) {
    for (double w = 1000.0; w >= 50.0; w /= std::pow(10.0, 1.0 / 24.0)) grid.push_back(w);
  } else {
    grid.push_back(-1.0);
  }
  double failed = 0.0;
  std::string failed_why;
  for (double w : grid) {
    const Conditions c = with(conditions, w, rho_f, rho_n);
    std::vector<JointMargin> m;
    const std::string why = margins_of(c, &m);
    if (why.empty()) {
      t.ok = true;
      t.omega0 = w > 0 ? w : c.front().second.front().eso_omega0_rad_s;
      t.next_omega0 = failed;
      t.next_fails = failed_why;
      t.margins = m;
      if (identified.empty()) t.rho_f = c.front().second.front().rho_f_nm;
      if (identified.empty()) t.rho_n = c.front().second.front().rho_n_nm;
      return t;
    }
    failed = w;
    failed_why = why;
  }
  t.error = search_omega0
                ? "no ESO bandwidth from 1000 down to 50 rad/s keeps the margins: " + failed_why
                : failed_why;
  return t;
}

}  // namespace mrm::identify
