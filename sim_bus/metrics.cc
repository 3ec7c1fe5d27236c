// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/metrics.h"

#include <algorithm>
#include <cmath>

namespace mrm::sim {

const std::vector<MetricInfo>& joint_metric_table() {
#define MRM_METRIC_INFO(name, unit, doc) {#name, &JointMetrics::name, unit, doc},
  static const std::vector<MetricInfo> kTable = {MRM_JOINT_METRICS(MRM_METRIC_INFO)};
#undef MRM_METRIC_INFO
  return kTable;
}

MetricsAccumulator::MetricsAccumulator(int n, double period_s, std::vector<EventWindow> windows,
                                       MetricsOptions options)
    : n_(n),
      h_(period_s),
      windows_(std::move(windows)),
      o_(options),
      e_(n),
      edot_(n),
      tau_(n),
      qdot_des_(n),
      x3_(n),
      dist_(n),
      sat_(n) {}

void MetricsAccumulator::reserve(uint64_t cycles) {
  // Records before settle_s are not kept (hrt_add(), add()); one more for rounding.
  const double skipped = std::floor(o_.settle_s / h_);
  const size_t keep = static_cast<size_t>(std::max(0.0, static_cast<double>(cycles) - skipped)) + 1;
  t_.reserve(keep);
  for (int i = 0; i < n_; ++i) {
    for (auto* v : {&e_[i], &edot_[i], &tau_[i], &qdot_des_[i], &x3_[i], &dist_[i]})
      v->reserve(keep);
    sat_[i].reserve(keep);
  }
  room_ = std::max(room_, keep);
}

void MetricsAccumulator::hrt_add(const CycleRecord& r) noexcept {
  if (r.t < o_.settle_s - 1e-12) return;
  if (t_.size() >= room_) {
    ++dropped_;
    return;
  }
  append(r);  // within every vector's capacity: no allocation
}

void MetricsAccumulator::add(const CycleRecord& r) {
  if (r.t < o_.settle_s - 1e-12) return;
  append(r);
}

void MetricsAccumulator::append(const CycleRecord& r) {
  t_.push_back(r.t);
  for (int i = 0; i < n_; ++i) {
    const JointCycle& j = r.joint[i];
    e_[i].push_back(j.q - j.q_des);
    edot_[i].push_back(j.qdot - j.qdot_des);
    tau_[i].push_back(j.tau_nm);
    qdot_des_[i].push_back(j.qdot_des);
    x3_[i].push_back(j.x3);
    dist_[i].push_back(j.disturbance_nm);
    sat_[i].push_back(j.saturated ? 1 : 0);
  }
}

namespace {

bool near_event(double t, const std::vector<EventWindow>& w, double margin) {
  for (const EventWindow& e : w) {
    if (t >= e.start_s - margin && t <= e.end_s + margin) return true;
  }
  return false;
}

// A 2nd-order Butterworth high-pass at fc, discretised with the bilinear
// transform (prewarped at fc, so the -3 dB point stays at fc). It passes
// 10 Hz at 0.970 and 0.05 Hz at 1e-4. The state starts as if x_before had
// been applied forever (x1 = x2 = x_before, y1 = y2 = 0).
std::vector<double> highpass(const std::vector<double>& x, double h, double fc, double x_before) {
  std::vector<double> y(x.size(), 0.0);
  if (x.empty()) return y;
  const double k = std::tan(M_PI * fc * h), q = M_SQRT1_2;
  const double norm = 1.0 / (1.0 + k / q + k * k);
  const double b0 = norm, b1 = -2.0 * norm, b2 = norm;
  const double a1 = 2.0 * (k * k - 1.0) * norm, a2 = (1.0 - k / q + k * k) * norm;
  double x1 = x_before, x2 = x_before, y1 = 0, y2 = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double v = b0 * x[i] + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x[i];
    y2 = y1;
    y1 = v;
    y[i] = v;
  }
  return y;
}

// Share of the torque's AC power above fc: the high-pass above against the
// signal minus its mean.
double hf_power_share(const std::vector<double>& x, double h, double fc) {
  if (x.size() < 4) return 0.0;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> ac(x.size());
  for (size_t i = 0; i < x.size(); ++i) ac[i] = x[i] - mean;
  const std::vector<double> y = highpass(ac, h, fc, 0.0);  // from rest
  double p_all = 0, p_hf = 0;
  for (size_t i = 0; i < ac.size(); ++i) {
    p_all += ac[i] * ac[i];
    p_hf += y[i] * y[i];
  }
  return p_all > 0.0 ? p_hf / p_all : 0.0;
}

}  // namespace

double max_window_hf_rms(const std::vector<double>& x, double h, double t0, double cutoff_hz,
                         double window_s, double hop_s, double* start_s,
                         const std::vector<char>* excluded) {
  *start_s = t0;
  const size_t w = static_cast<size_t>(std::llround(window_s / h));
  if (w == 0 || x.size() < w) return 0.0;
  // Started on x[0]: the error at settle_s is not a step the filter should ring on.
  const std::vector<double> y = highpass(x, h, cutoff_hz, x[0]);
  // Prefix sums of y^2: every window's power in O(1).
  // and of the excluded samples: whether a window is clear, in O(1).
  std::vector<double> c(y.size() + 1, 0.0);
  std::vector<size_t> bad(y.size() + 1, 0);
  for (size_t i = 0; i < y.size(); ++i) {
    c[i + 1] = c[i] + y[i] * y[i];
    bad[i + 1] = bad[i] + (excluded && (*excluded)[i] ? 1 : 0);
  }
  const size_t hop = std::max<size_t>(1, static_cast<size_t>(std::llround(hop_s / h)));
  double best = 0.0;
  for (size_t s = 0; s + w <= y.size(); s += hop) {
    if (bad[s + w] != bad[s]) continue;
    const double p = (c[s + w] - c[s]) / static_cast<double>(w);
    if (p > best) {
      best = p;
      *start_s = t0 + static_cast<double>(s) * h;
    }
  }
  return std::sqrt(best);
}

std::vector<JointMetrics> MetricsAccumulator::finish() const {
  std::vector<JointMetrics> out(n_);
  const size_t m = t_.size();
  const double span = m > 1 ? (t_.back() - t_.front()) : 0.0;
  std::vector<char> near_events(m);  // within event_margin_s of a human-contact event
  for (size_t k = 0; k < m; ++k) near_events[k] = near_event(t_[k], windows_, o_.event_margin_s);
  for (int i = 0; i < n_; ++i) {
    JointMetrics& jm = out[i];
    jm.joint = i + 1;
    if (m == 0) continue;
    double se = 0, sv = 0, tv = 0;
    size_t sat = 0;
    std::vector<double> abs_v(m);
    for (size_t k = 0; k < m; ++k) {
      const double e = std::fabs(e_[i][k]), v = std::fabs(edot_[i][k]);
      abs_v[k] = v;
      jm.max_abs_pos_err_rad = std::max(jm.max_abs_pos_err_rad, e);
      jm.max_abs_vel_err_rad_s = std::max(jm.max_abs_vel_err_rad_s, v);
      se += e * e;
      sv += v * v;
      if (k > 0) tv += std::fabs(tau_[i][k] - tau_[i][k - 1]);
      sat += sat_[i][k];
      if (std::fabs(qdot_des_[i][k]) < o_.reversal_speed_rad_s) {
        jm.max_abs_vel_err_reversal_rad_s = std::max(jm.max_abs_vel_err_reversal_rad_s, v);
      } else if (!near_events[k]) {
        jm.max_abs_vel_err_quiet_rad_s = std::max(jm.max_abs_vel_err_quiet_rad_s, v);
      }
    }
    jm.rms_pos_err_rad = std::sqrt(se / m);
    jm.rms_vel_err_rad_s = std::sqrt(sv / m);
    jm.torque_tv_nm_s = span > 0 ? tv / span : 0.0;
    jm.saturation_fraction = static_cast<double>(sat) / m;
    jm.torque_hf_power_share = hf_power_share(tau_[i], h_, o_.hf_cutoff_hz);
    jm.osc_rms_rad_s = max_window_hf_rms(edot_[i], h_, t_.front(), o_.osc_cutoff_hz,
                                         o_.osc_window_len_s, o_.osc_hop_s, &jm.osc_window_s);
    double quiet_start = 0.0;
    jm.osc_quiet_rms_rad_s =
        max_window_hf_rms(edot_[i], h_, t_.front(), o_.osc_cutoff_hz, o_.osc_window_len_s,
                          o_.osc_hop_s, &quiet_start, &near_events);
    {  // correlation of -x3 with the injected torque inside the events
      double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      for (size_t k = 0; k < m; ++k) {
        bool in = false;
        for (const EventWindow& w : windows_)
          in = in || (t_[k] >= w.start_s && t_[k] <= w.end_s + 0.05);
        if (!in) continue;
        const double a = -x3_[i][k], b = dist_[i][k];
        n += 1;
        sa += a;
        sb += b;
        saa += a * a;
        sbb += b * b;
        sab += a * b;
      }
      const double va = saa - sa * sa / std::max(n, 1.0), vb = sbb - sb * sb / std::max(n, 1.0);
      if (n > 2 && va > 0 && vb > 0) {
        jm.eso_disturbance_corr = (sab - sa * sb / n) / std::sqrt(va * vb);
      }
    }
    std::vector<double> sorted = abs_v;
    const size_t idx = std::min(m - 1, static_cast<size_t>(std::ceil(0.99 * m)) - 1);
    std::nth_element(sorted.begin(), sorted.begin() + idx, sorted.end());
    jm.p99_abs_vel_err_rad_s = sorted[idx];
    // Per event: peaks inside the window (+ margin after), and recovery.
    const double settle_band = 2.0 * std::max(jm.max_abs_vel_err_quiet_rad_s, 1e-6);
    for (const EventWindow& w : windows_) {
      EventMetrics em;
      em.kind = w.kind;
      em.start_s = w.start_s;
      em.end_s = w.end_s;
      double last_out = w.end_s;
      for (size_t k = 0; k < m; ++k) {
        if (t_[k] < w.start_s || t_[k] > w.end_s + o_.event_margin_s) continue;
        em.peak_abs_pos_err_rad = std::max(em.peak_abs_pos_err_rad, std::fabs(e_[i][k]));
        em.peak_abs_vel_err_rad_s = std::max(em.peak_abs_vel_err_rad_s, abs_v[k]);
        if (t_[k] >= w.end_s && abs_v[k] > settle_band) last_out = t_[k];
      }
      em.recovery_s = last_out - w.end_s;
      jm.events.push_back(em);
    }
  }
  return out;
}

}  // namespace mrm::sim
