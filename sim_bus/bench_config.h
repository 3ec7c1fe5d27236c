// A whole bench as loaded from config/: the plant, each joint's controller
// parameters per control condition (Table 1), and the situations (Table 2).
// Plain data; bench_config/config_loader fills and validates it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "firmware/control/joint_params.h"
#include "firmware/control/trajectory.h"
#include "firmware/module/safety_params.h"
#include "firmware/protocol/wire_table.h"
#include "sim_bus/disturbance.h"
#include "sim_bus/plant_params.h"

namespace mrm::sim {

struct Situation {
  std::string name;       // delighting | sadness | fusion | ...
  std::string condition;  // key into BenchConfig::control (Table 1 row)
  double duration_s = 120.0;
  uint64_t seed = 1;
  // Desired trajectory per joint of the paper's 2-joint bench; a bench joint
  // picks one with trajectory_of_joint and scales it.
  std::vector<std::vector<control::SineTerm>> trajectories;
  std::vector<HandshakeSpec> handshakes;
  std::vector<PulseTrainSpec> pulses;
};

struct JointBench {
  int trajectory_of_joint = 1;  // 1-based index into Situation::trajectories
  double trajectory_scale = 1.0;
};

// One CAN interface of the arm and the joints on it (1-based joint numbers).
struct BusSegment {
  std::string interface;  // can0, vcan1, ...
  std::vector<int> joints;
};

// The bench's bus (bench file `bus:`, optional: without it one classic bus at
// 1 Mbit/s carries every joint). The format is declared here once; every
// program of the bench (mrm-sim, mrm-joint, mrm-master, the in-process runner,
// mrm-trace) takes it from here.
struct BusPlan {
  wire::BusFormat format = wire::BusFormat::kClassic;
  double bitrate_bps = 1e6;       // nominal (classic, FD arbitration phase)
  double data_bitrate_bps = 5e6;  // FD data phase (BRS)
  double load_limit = 0.7;        // mrm-trace busload / mrm-lab --bus: the design margin
  std::vector<BusSegment> buses;  // empty: one bus, the command line's, every joint on it
};

struct BenchConfig {
  std::string name;
  std::string source;  // file it came from
  PlantParams plant;
  std::vector<JointBench> joints;
  // condition name -> per-joint controller parameters
  std::map<std::string, std::vector<control::JointControlParams>> control;
  std::map<std::string, Situation> situations;
  double period_s = 1e-3;
  module::SafetyParams safety;             // every joint module's supervision
  uint32_t amplifier_watchdog_cycles = 5;  // simulated amplifier: no command -> zero torque
  double lockstep_timeout_s = 0.5;         // mrm-sim: wait this long for a cycle's commands
  BusPlan bus;
};

// Joint i's (0-based) desired trajectory in a situation: the situation's
// trajectory_of_joint, scaled. The simulator (for metrics) and the joint's
// firmware (to track it) both build it here, so they cannot disagree.
control::SineTrajectory joint_trajectory(const BenchConfig& bench, const Situation& sit, int i);

}  // namespace mrm::sim
