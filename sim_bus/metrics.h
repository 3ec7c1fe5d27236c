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
  std::vector<EventMetrics> events;
};

struct MetricsOptions {
  double settle_s = 5.0;
  double event_margin_s = 3.0;
  double reversal_speed_rad_s = 5e-3;
  double hf_cutoff_hz = 20.0;
};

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
  std::vector<std::vector<double>> e_, edot_, tau_, qdot_des_;
  std::vector<std::vector<char>> sat_;
};

}  // namespace mrm::sim
