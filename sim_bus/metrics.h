// SPDX-License-Identifier: Apache-2.0
// The metrics of control-law.md, made reproducible: on the true simulated
// states from t >= settle_s, per joint.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim_bus/cycle_record.h"
#include "sim_bus/disturbance.h"

namespace mrm::sim {

struct EventMetrics {
  std::string kind;
  double start_s = 0.0, end_s = 0.0;
  double peak_abs_pos_err_rad = 0.0;
  double peak_abs_vel_err_rad_s = 0.0;
  double recovery_s =
      0.0;  // from the window's end until |vel err| stays below the quiet bound x2 for 1 s
};

// The scalar metrics of one joint, declared once: JointMetrics' members,
// metrics.json's keys (sim_bus/metrics_report.cc writes them, bus_run.cc
// reads mrm-sim's back), the report's tables. X(name, unit, meaning)
// clang-format off
#define MRM_JOINT_METRICS(X)                                                                      \
  X(max_abs_pos_err_rad,            "rad",   "max |e|, t >= settle")                              \
  X(rms_pos_err_rad,                "rad",   "rms e")                                             \
  X(max_abs_vel_err_rad_s,          "rad/s", "max |e_v|")                                         \
  X(max_abs_vel_err_quiet_rad_s,    "rad/s", "max |e_v| outside +-3 s of the contact events")     \
  X(max_abs_vel_err_reversal_rad_s, "rad/s", "max |e_v| where |qdot_des| < 5e-3 (reported apart)") \
  X(p99_abs_vel_err_rad_s,          "rad/s", "99th percentile of |e_v|")                          \
  X(rms_vel_err_rad_s,              "rad/s", "rms e_v")                                           \
  X(torque_tv_nm_s,                 "Nm/s",  "torque total variation: sum |dtau| / T")            \
  X(torque_hf_power_share,          "1",     "power of tau above 20 Hz / total AC power")         \
  X(saturation_fraction,            "1",     "share of cycles at the torque limit")               \
  X(osc_rms_rad_s,                  "rad/s", "largest 1 s RMS of e_v high-passed at 5 Hz (events included)") \
  X(osc_window_s,                   "s",     "start of that worst window")                        \
  X(osc_quiet_rms_rad_s,            "rad/s", "the same over windows clear of every event")        \
  X(eso_disturbance_corr,           "1",     "Pearson correlation of -x3 with the injected torque over the events")
// clang-format on
#define MRM_METRIC_MEMBER(name, unit, doc) double name = 0.0;

// Sustained oscillation (osc_*): the largest RMS over any osc_window_s-long
// window (t >= settle_s) of the velocity error high-passed at osc_cutoff_hz.
// Events are not excluded from osc_rms_rad_s: a ringing that a tap starts and
// that does not die out is what it is meant to catch; osc_quiet_rms_rad_s is
// what the loop does on its own, without a human forcing it. The ESO
// correlation is near 1 in mode B, where the torque is unmeasured and acts on
// the rotor (x3 ~ -d/J); near 0 in mode A, where the torque sensor carries it;
// 0 without events.
struct JointMetrics {
  int joint = 0;  // 1-based
  MRM_JOINT_METRICS(MRM_METRIC_MEMBER)
  std::vector<EventMetrics> events;
};

struct MetricInfo {
  const char* name;
  double JointMetrics::*member;
  const char* unit;
  const char* doc;
};
// Every scalar metric, in declaration order.
const std::vector<MetricInfo>& joint_metric_table();

struct MetricsOptions {
  double settle_s = 5.0;
  double event_margin_s = 3.0;
  double reversal_speed_rad_s = 5e-3;
  double hf_cutoff_hz = 20.0;
  double osc_cutoff_hz = 5.0;  // oscillation band: above this
  double osc_window_len_s = 1.0;
  double osc_hop_s = 0.01;  // finer than the 0.5 s asked for: costs nothing with prefix sums
};

// The oscillation figure of one signal x sampled every h s from time t0: the
// largest RMS over windows of window_s (start every hop_s) of x high-passed at
// cutoff_hz; *start_s is the worst window's start. Windows holding a sample
// with (*excluded)[k] set are skipped (nullptr: none). 0 when no window fits.
double max_window_hf_rms(const std::vector<double>& x, double h, double t0, double cutoff_hz,
                         double window_s, double hop_s, double* start_s,
                         const std::vector<char>* excluded = nullptr);

class MetricsAccumulator {
 public:
  MetricsAccumulator(int n, double period_s, std::vector<EventWindow> windows,
                     MetricsOptions options = {});
  // Makes room for a run of `cycles` records up front, for hrt_add(). A vector
  // doubling in mid-run (15 of them at once for two joints, at 32768 samples) once
  // stalled mrm-sim inside user-mode Linux for over a second at cycle 37769 of every
  // 40 s bus run: the joints' sensor deadline fired (held cycle).
  void reserve(uint64_t cycles);
  // What reserve(cycles) takes for `joints` joints at most (bytes): t, six
  // doubles and a saturation flag a joint a cycle. Said before a run starts.
  static constexpr uint64_t bytes_kept(uint64_t cycles, int joints) noexcept {
    return cycles * (sizeof(double) + static_cast<uint64_t>(joints) * (6 * sizeof(double) + 1));
  }
  // HARD-REAL-TIME: keeps r within the reserved room only, never grows; a record
  // past it is not kept but counted (dropped()).
  void hrt_add(const CycleRecord& r) noexcept;
  // Keeps r, growing past the reserved room as needed (a run without a deadline).
  void add(const CycleRecord& r);
  uint64_t dropped() const noexcept { return dropped_; }
  std::vector<JointMetrics> finish() const;

 private:
  int n_;
  double h_;
  std::vector<EventWindow> windows_;
  MetricsOptions o_;
  std::vector<double> t_;
  std::vector<std::vector<double>> e_, edot_, tau_, qdot_des_, x3_, dist_;
  std::vector<std::vector<char>> sat_;
  size_t room_ = 0;  // records every vector has reserved room for
  uint64_t dropped_ = 0;
  void append(const CycleRecord& r);
};

}  // namespace mrm::sim
