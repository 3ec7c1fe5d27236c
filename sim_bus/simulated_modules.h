// SPDX-License-Identifier: Apache-2.0
// The simulated joint modules: what stands in for the lab's QPIDe board and
// linear power amplifier. It owns the plant, the sensors, the human-contact
// disturbance and the reference trajectories (for the metrics only: each
// joint controller generates its own). One cycle: sample() the sensors, then
// hrt_apply() the joints' torque commands for the period. Used in-process by
// mrm-lab and over CAN by mrm-sim, so both produce the same records.
//
// HARD-REAL-TIME (hrt_apply): the plant's numeric step on fixed-size arrays (no
// heap: rt.SimModulesNoAlloc). The physics below it keeps its own names: the
// hrt_ call-site check (tests/format/check_hrt_calls.py) stops here.
#pragma once

#include <memory>
#include <vector>

#include "firmware/control/trajectory.h"
#include "sim_bus/bench_config.h"
#include "sim_bus/cycle_record.h"
#include "sim_bus/disturbance.h"
#include "sim_bus/plant.h"
#include "sim_bus/sensors.h"

namespace mrm::sim {

struct SensorReading {
  double encoder_rad = 0.0;        // quantized by the encoder
  double tau_sensor_nm = 0.0;      // with bias and noise
  bool has_motor_encoder = false;  // the module declares one (position_sensors motor, both)
  double theta_rad = 0.0;          // its angle / gear ratio (the MOTOR frame quantizes it)
};

class SimulatedModules {
 public:
  SimulatedModules(const BenchConfig& bench, const Situation& situation, uint64_t seed);
  int joints() const noexcept { return n_; }
  // Joint i's amplifier limit (the condition's tau_max): it clips, and the
  // endpoint's plausibility check refuses commands beyond it.
  double torque_limit_nm(int i) const noexcept { return tau_limit_[i]; }
  double period_s() const noexcept { return h_; }
  uint64_t cycle() const noexcept { return k_; }
  double time_s() const noexcept { return static_cast<double>(k_) * h_; }
  // The sensor frame contents of joint i for the current cycle.
  const SensorReading& reading(int i) const noexcept { return readings_[i]; }
  // The desired trajectory of joint i (what its controller is configured with).
  const control::SineTrajectory& trajectory(int i) const { return traj_[i]; }
  // Applies torques (motor side) for one period; fills the record of the cycle
  // that started at time_s(); then samples the sensors for the next cycle.
  void hrt_apply(const double* tau_nm, const double* x3, CycleRecord* record) noexcept;
  const DisturbanceProfile& disturbance() const { return dist_; }
  double disturbance_at(double t, int i) const;

 private:
  void sample();
  int n_;
  double h_;
  uint64_t k_ = 0;
  PlantParams pp_;
  Plant plant_;
  DisturbanceProfile dist_;
  std::vector<JointSensors> sensors_;
  std::vector<control::SineTrajectory> traj_;
  std::vector<SensorReading> readings_;
  std::vector<double> tau_limit_;  // amplifier limit = the condition's tau_max
};

}  // namespace mrm::sim
