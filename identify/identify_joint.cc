// SPDX-License-Identifier: Apache-2.0
#include "identify/identify_joint.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "identify/sensor_noise.h"
#include "identify/signal.h"

namespace mrm::identify {

namespace {

constexpr int kSmoothHalf = 8;        // the zero-phase low-pass (~20 Hz at 1 kHz)
constexpr int kSteadyHalf = 40;       // a constant velocity over +-40 samples
constexpr int kBlock = 20;            // samples averaged per Stribeck point
constexpr int kExciteHalf = 600;      // the multi-sine detector's window
constexpr double kExciteAccel = 1.0;  // rad/s^2 rms: excited
constexpr double kDominance = 3.0;    // the excited joint's rms acceleration over the others'
constexpr double kMaxMissing = 0.005;
constexpr double kReversalClear = 0.05;  // rad/s

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// The per-cycle signals of one joint over the enabled part of the trace.
struct Signals {
  std::vector<double> q, qs, v, a, y_sensed, tau_avg, tau_prev;
};

Signals signals_of(const JointSeries& s, size_t k0, size_t k1, double gear, double h) {
  Signals g;
  double q_last = s.q[k0];
  for (size_t k = k0; k <= k1; ++k) {
    if (s.have_sensor[k]) q_last = s.q[k];
    g.q.push_back(q_last);
    const double tau_prev = k > 0 ? s.tau[k - 1] : s.tau[k];
    g.y_sensed.push_back(tau_prev - s.tau_s[k] / gear);
    g.tau_prev.push_back(tau_prev);
    g.tau_avg.push_back(0.5 * (tau_prev + s.tau[k]));
  }
  g.qs = smooth(g.q, kSmoothHalf);
  g.v = first_difference(g.qs, h);
  g.a = second_difference(g.qs, h);
  return g;
}

// 1 / sum w^2 of the low-pass's kernel: how many samples one independent
// sample spans after it (scales the covariance of smoothed regressions).
double correlation_length() {
  std::vector<double> impulse(200, 0.0);
  impulse[100] = 1.0;
  double s2 = 0.0;
  for (double w : smooth(impulse, kSmoothHalf)) s2 += w * w;
  return 1.0 / s2;
}

// True where a velocity is constant over +-kSteadyHalf samples (within 2 %
// and the encoder's resolution).
std::vector<char> constant_velocity(const std::vector<double>& v) {
  const int n = static_cast<int>(v.size());
  std::vector<char> steady(v.size(), 0);
  for (int k = kSteadyHalf; k + kSteadyHalf < n; ++k) {
    double lo = v[k], hi = v[k];
    for (int j = k - kSteadyHalf; j <= k + kSteadyHalf; ++j) {
      lo = std::min(lo, v[j]);
      hi = std::max(hi, v[j]);
    }
    steady[k] = (hi - lo) < 0.02 * std::fabs(v[k]) + 3e-4;
  }
  return steady;
}

// Blocks where joint i moves at a constant velocity and every other joint
// does too: the rotor's equation of joint i carries Im times the earlier
// joints' accelerations, which must not leak into the offset (the bias).
std::vector<SteadyBlock> steady_blocks(const std::vector<Signals>& all, size_t i) {
  const Signals& g = all[i];
  const int n = static_cast<int>(g.v.size());
  std::vector<char> steady = constant_velocity(g.v);
  for (int k = 0; k < n; ++k) steady[k] = steady[k] && std::fabs(g.v[k]) >= 1e-3;
  for (size_t j = 0; j < all.size(); ++j) {
    if (j == i) continue;
    const std::vector<char> other = constant_velocity(all[j].v);
    for (int k = 0; k < n; ++k) steady[k] = steady[k] && other[k];
  }
  std::vector<SteadyBlock> blocks;
  SteadyBlock acc;
  int count = 0;
  for (int k = 0; k < n; ++k) {
    if (!steady[k] || (count > 0 && (g.v[k] > 0) != (acc.v > 0))) {
      count = 0;
      acc = {};
      if (!steady[k]) continue;
    }
    acc.v += g.v[k], acc.q += g.qs[k], acc.y += g.y_sensed[k];
    if (++count == kBlock) {
      blocks.push_back({acc.v / kBlock, acc.q / kBlock, acc.y / kBlock});
      count = 0;
      acc = {};
    }
  }
  return blocks;
}

// The running rms acceleration of a joint (over ~ +-kExciteHalf samples).
std::vector<double> rms_acceleration(const Signals& g) {
  std::vector<double> a2(g.a.size());
  for (size_t k = 0; k < g.a.size(); ++k) a2[k] = g.a[k] * g.a[k];
  std::vector<double> ms = smooth(a2, kExciteHalf / 3);
  for (double& x : ms) x = std::sqrt(x);
  return ms;
}

// Runs [begin, end) of samples where joint i alone is excited: its rms
// acceleration above kExciteAccel and kDominance times every other joint's
// (the sweeps move all joints alike; a held joint still yields a little to
// the coupling, which the regression takes as a regressor).
std::vector<std::pair<int, int>> excited_runs(const std::vector<Signals>& all, size_t i) {
  const int n = static_cast<int>(all[i].a.size());
  std::vector<std::vector<double>> rms;
  for (const Signals& g : all) rms.push_back(rms_acceleration(g));
  std::vector<std::pair<int, int>> runs;
  int start = -1;
  for (int k = 0; k <= n; ++k) {
    bool on = k < n && rms[i][k] > kExciteAccel;
    for (size_t j = 0; on && j < all.size(); ++j) {
      if (j != i && rms[j][k] * kDominance > rms[i][k]) on = false;
    }
    if (on && start < 0) start = k;
    if (!on && start >= 0) {
      const int trim = 300;  // the fades
      if (k - start > 2000) runs.push_back({start + trim, k - trim});
      start = -1;
    }
  }
  return runs;
}

// Least squares y = X b with covariance scaled by the correlation length.
Eigen::VectorXd least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                              Eigen::MatrixXd* cov, double* rms) {
  const Eigen::VectorXd b = X.colPivHouseholderQr().solve(y);
  const double sse = (X * b - y).squaredNorm();
  const double dof = static_cast<double>(X.rows() - X.cols());
  *rms = std::sqrt(sse / static_cast<double>(X.rows()));
  *cov = (sse / dof) * correlation_length() * (X.transpose() * X).inverse();
  return b;
}

PostureInertia posture_inertia(const std::vector<Signals>& all, size_t i, int b, int e,
                               const FrictionModel& f, double gear, double h0) {
  const Signals& g = all[i];
  const int n = e - b;
  // The applied torque less the friction the sweeps found, low-passed alike.
  std::vector<double> r(g.q.size()), r1(g.q.size());
  for (size_t k = 0; k < g.q.size(); ++k) {
    r[k] = g.tau_avg[k] - (f.at(g.v[k], g.qs[k]) - f.offset);
    r1[k] = g.y_sensed[k] - f.at(g.v[k], g.qs[k]);
  }
  r = smooth(r, kSmoothHalf);
  r1 = smooth(r1, kSmoothHalf);
  double qm = 0.0;
  for (int k = b; k < e; ++k) qm += g.qs[k] / n;
  // Rows away from velocity reversals: there the friction steps by 2 fc
  // within a sample, and the low-pass spreads any misfit of its timing,
  // which correlates with the acceleration (largest at a reversal).
  std::vector<int> rows;
  const int reach = 3 * kSmoothHalf;
  for (int k = b; k < e; ++k) {
    bool clear = true;
    for (int j = std::max(0, k - reach); clear && j <= std::min(e - 1, k + reach); ++j)
      clear = std::fabs(g.v[j]) > kReversalClear;
    if (clear) rows.push_back(k);
  }
  const int m = static_cast<int>(rows.size());
  const int others = static_cast<int>(all.size()) - 1;
  Eigen::MatrixXd X(m, 4 + others), X1(m, 2);
  Eigen::VectorXd y(m), y1(m);
  for (int row = 0; row < m; ++row) {
    const int k = rows[row];
    const double dq = g.qs[k] - qm;
    X(row, 0) = gear * g.a[k];
    X(row, 1) = 1.0;
    X(row, 2) = dq;
    X(row, 3) = dq * dq;
    int c = 4;
    for (size_t j = 0; j < all.size(); ++j) {
      if (j != i) X(row, c++) = all[j].a[k];
    }
    y(row) = r[k];
    X1(row, 0) = gear * g.a[k];
    X1(row, 1) = 1.0;
    y1(row) = r1[k];
  }
  PostureInertia p;
  Eigen::MatrixXd cov, cov1;
  double rms1 = 0.0;
  const Eigen::VectorXd th = least_squares(X, y, &cov, &p.residual_rms);
  const Eigen::VectorXd th1 = least_squares(X1, y1, &cov1, &rms1);
  p.motor_inertia = {th(0), 1.96 * std::sqrt(cov(0, 0))};
  p.rotor_inertia = {th1(0), 1.96 * std::sqrt(cov1(0, 0))};
  for (const Signals& s : all) {
    double m = 0.0;
    for (int k = b; k < e; ++k) m += s.qs[k] / n;
    p.angles.push_back(m);
  }
  p.t0 = h0 + b * 1.0;
  p.t1 = h0 + e * 1.0;
  return p;
}

}  // namespace

JointIdentification identify_joint(const TraceSeries& trace, int joint, const ModuleDeclared& m) {
  JointIdentification out;
  const std::string who = "joint " + std::to_string(joint + 1) + ": ";
  const JointSeries& s = trace.joints[static_cast<size_t>(joint)];
  const double h = m.period_s;
  if (s.fault != FaultCode::kNone) {
    out.error = who + "faulted in the trace (" + to_string(s.fault) +
                fmt(" at t = %.3f s): not a clean identification run", s.fault_cycle * h);
    return out;
  }
  // The enabled span of every joint (the identification mode drives them all).
  size_t k0 = trace.cycles, k1 = 0;
  for (const JointSeries& j : trace.joints) {
    for (size_t k = 0; k < trace.cycles; ++k) {
      if (j.enabled[k]) k0 = std::min(k0, k), k1 = std::max(k1, k);
    }
  }
  if (k0 >= k1 || !s.enabled[k0 + (k1 - k0) / 2]) {
    out.error = who + "its amplifier was never enabled: the trace has no excitation";
    return out;
  }
  size_t missing = 0;
  for (size_t k = k0; k <= k1; ++k) missing += !s.have_sensor[k] || !s.have_command[k];
  if (static_cast<double>(missing) > kMaxMissing * static_cast<double>(k1 - k0 + 1)) {
    out.error = who + fmt("lagged: %.0f of %.0f cycles without its SENSOR or COMMAND frame",
                          static_cast<double>(missing), static_cast<double>(k1 - k0 + 1));
    return out;
  }
  std::vector<Signals> all;
  for (const JointSeries& j : trace.joints) all.push_back(signals_of(j, k0, k1, m.gear_ratio, h));
  out.blocks = steady_blocks(all, static_cast<size_t>(joint));
  size_t pos = 0, neg = 0;
  for (const SteadyBlock& b : out.blocks) {
    (b.v > 0 ? pos : neg) += 1;
    out.fastest_sweep = std::max(out.fastest_sweep, std::fabs(b.v));
    out.slowest_sweep =
        out.slowest_sweep == 0.0 ? std::fabs(b.v) : std::min(out.slowest_sweep, std::fabs(b.v));
  }
  if (pos < 20 || neg < 20) {
    out.error = who + "no constant-velocity sweeps " +
                (pos < 20 && neg < 20 ? std::string("in either direction")
                                      : std::string(pos < 20 ? "in the positive direction"
                                                             : "in the negative direction")) +
                " (the Stribeck curve needs both): the trace has no identification excitation";
    return out;
  }
  {
    const Signals& g = all[static_cast<size_t>(joint)];
    std::vector<char> steady = constant_velocity(g.v);
    for (size_t k = 0; k < steady.size(); ++k) steady[k] = steady[k] && std::fabs(g.v[k]) >= 1e-3;
    out.noise = measure_noise(g.q, g.y_sensed, g.tau_prev, steady, m.gear_ratio);
  }
  out.friction = fit_friction(out.blocks);
  if (!out.friction.ok) {
    out.error = who + out.friction.error;
    return out;
  }
  const double stribeck_v = 1.0 / std::sqrt(std::max(out.friction.ftau.value, 1e-9));
  if (out.fastest_sweep < 1.5 * stribeck_v) {
    out.error =
        who + fmt("the fastest sweep (%.3f rad/s) does not pass the Stribeck region "
                  "(1/sqrt(f_tau) = %.3f rad/s; needs %.3f rad/s): raise the velocity limit",
                  out.fastest_sweep, stribeck_v, 1.5 * stribeck_v);
    return out;
  }
  out.bias_nm = {-m.gear_ratio * out.friction.offset.value,
                 m.gear_ratio * out.friction.offset.ci95};
  for (const auto& [b, e] : excited_runs(all, static_cast<size_t>(joint))) {
    PostureInertia p = posture_inertia(all, static_cast<size_t>(joint), b, e, out.friction.model,
                                       m.gear_ratio, 0.0);
    p.t0 = static_cast<double>(k0 + b) * h;
    p.t1 = static_cast<double>(k0 + e) * h;
    out.inertia.push_back(p);
  }
  if (out.inertia.empty()) {
    out.error = who +
                "no periodic excitation with the other joints still (the multi-sine): "
                "the motor-side inertia needs it";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace mrm::identify
