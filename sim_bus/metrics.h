// The metrics of control-law.md, made reproducible: on the true simulated
// states from t >= settle_s, per joint.
#pragma once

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

struct JointMetrics {
  int joint = 0;  // 1-based
  double max_abs_pos_err_rad = 0.0;
  double rms_pos_err_rad = 0.0;
  double max_abs_vel_err_rad_s = 0.0;
  double max_abs_vel_err_quiet_rad_s = 0.0;     // outside +-3 s of events
  double max_abs_vel_err_reversal_rad_s = 0.0;  // where |qdot_des| < 5e-3 (reported apart)
  double p99_abs_vel_err_rad_s = 0.0;
  double rms_vel_err_rad_s = 0.0;
  double torque_tv_nm_s = 0.0;         // sum |dtau| / T
  double torque_hf_power_share = 0.0;  // power of tau above 20 Hz / total AC power
  double saturation_fraction = 0.0;
  // Sustained oscillation: the largest RMS over any osc_window_s-long window
  // (t >= settle_s) of the velocity error high-passed at osc_cutoff_hz, and
  // where that window starts. Events are not excluded: a ringing that a tap
  // starts and that does not die out is what this is meant to catch.
  double osc_rms_rad_s = 0.0;
  double osc_window_s = 0.0;  // start time of the worst window
  // The same over windows clear of every event (+- event_margin_s): what the
  // loop does on its own, without a human forcing it (e.g. fusion's beating).
  double osc_quiet_rms_rad_s = 0.0;
  // Does the ESO see the human-contact torque? Pearson correlation of -x3 with
  // the injected torque over the contact events (each window + 50 ms): near 1
  // in mode B, where the torque is unmeasured and acts on the rotor (x3 ~ -d/J);
  // near 0 in mode A, where the torque sensor carries it. 0 without events.
  double eso_disturbance_corr = 0.0;
  std::vector<EventMetrics> events;
};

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
  void add(const CycleRecord& r);
  std::vector<JointMetrics> finish() const;

 private:
  int n_;
  double h_;
  std::vector<EventWindow> windows_;
  MetricsOptions o_;
  std::vector<double> t_;
  std::vector<std::vector<double>> e_, edot_, tau_, qdot_des_, x3_, dist_;
  std::vector<std::vector<char>> sat_;
};

}  // namespace mrm::sim
