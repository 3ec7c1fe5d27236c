// SPDX-License-Identifier: Apache-2.0
// The arm as deployed: its period, bus plan, joints (each module's rotor and
// gear, its controller per condition) and the tasks it runs (a trajectory per
// joint). What mrm-joint and mrm-master need and nothing of a simulated
// plant; the simulator's bench (sim_bus/bench_config.h) extends it.
// Plain data; arm_config/arm_loader fills and validates it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "arm_config/key_file.h"
#include "firmware/control/joint_params.h"
#include "firmware/control/param_table.h"
#include "firmware/control/trajectory.h"
#include "firmware/interaction/interaction_params.h"
#include "firmware/module/joint_module.h"
#include "firmware/module/safety_params.h"
#include "firmware/protocol/wire_table.h"

// clang-format off
// X(name, default, min, max, unit, doc): the numbers of each section.
#define MRM_ARM_PARAMS(X, E)                                                                        \
  X(period_s,           1e-3, 1e-5, 0.1,   "s", "control period h")                                 \
  X(lockstep_timeout_s, 0.5,  1e-3, 600.0, "s", "lock-step: wait this long for a cycle's commands")

#define MRM_ARM_JOINT_PARAMS(X, E)                                                                  \
  X(trajectory_of_joint, 1.0, 1.0,   8.0,  "1", "which of the situation's trajectories (1-based)")  \
  X(trajectory_scale,    1.0, -10.0, 10.0, "1", "that trajectory's scale for this joint")

#define MRM_BUS_PARAMS(X, E)                                                                        \
  X(bitrate_bps,      1e6,  1e4,  1e6,   "bit/s", "nominal bit rate (FD: arbitration phase)")       \
  X(data_bitrate_bps, 5e6,  1e4,  1.2e7, "bit/s", "FD data phase (bit-rate switch)")                \
  X(load_limit,       0.7,  0.01, 1.0,   "1",     "design margin: busiest 10 ms window's bus load")

#define MRM_SITUATION_PARAMS(X, E)                                                                  \
  X(duration_s, 120.0, 1e-3, 1e5,  "s", "run length")                                              \
  X(seed,       1.0,   0.0,  1e15, "1", "noise and contact seed")

#define MRM_SINE_TERM_PARAMS(X, E)                                                                  \
  X(amplitude_rad, 0.1, -10.0, 10.0, "rad",   "amplitude")                                          \
  X(omega_rad_s,   1.0, 0.0,   1e3,  "rad/s", "angular frequency")
// clang-format on

namespace mrm::arm {

constexpr int kMaxJoints = 16;

// What one situation asks of the arm: the controller condition (Table 1 row)
// and the desired trajectories. Its contacts belong to the bench.
struct Situation {
  std::string name;       // delighting | sadness | fusion | ...
  std::string condition;  // key into ArmConfig::control
  double duration_s = 120.0;
  uint64_t seed = 1;
  // Desired trajectory per joint of the paper's 2-joint bench; a joint picks
  // one with trajectory_of_joint and scales it.
  std::vector<std::vector<control::SineTerm>> trajectories;
};

struct ArmJoint {
  int trajectory_of_joint = 1;  // 1-based index into Situation::trajectories
  double trajectory_scale = 1.0;
  // The contact monitor and yielding policy: the file's `interaction`
  // section, then the joint's own `interaction` entries over it.
  interaction::InteractionParams interaction;
};

// One CAN interface of the arm and the joints on it (1-based joint numbers).
struct BusSegment {
  std::string interface;  // can0, vcan1, ...
  std::vector<int> joints;
};

// The arm's bus (file section `bus:`, optional: without it one classic bus at
// 1 Mbit/s carries every joint). Every program takes the format from here.
struct BusPlan {
  wire::BusFormat format = wire::BusFormat::kClassic;
  // Authenticated frames (firmware/auth, PROTOCOL.md "Authentication"): FD
  // only, off by default; key_file: the master's record of every node's key
  // (arm_config/key_file.h), relative paths from the bench file's folder.
  bool authenticate = false;
  std::string key_file;  // as resolved (the bench file's folder + the entry)
  KeyRecord keys;        // its keys, loaded with the file
  uint32_t epoch = 1;    // the master's boot epoch of a bench run
  MRM_PARAM_MEMBERS(MRM_BUS_PARAMS)
  std::vector<BusSegment> buses;  // empty: one bus, the command line's, every joint on it
};

struct ArmConfig {
  std::string name;
  std::string source;  // file it came from
  std::vector<ArmJoint> joints;
  // condition name -> per-joint controller parameters
  std::map<std::string, std::vector<control::JointControlParams>> control;
  std::map<std::string, Situation> situations;
  MRM_PARAM_MEMBERS(MRM_ARM_PARAMS)
  module::SafetyParams safety;                 // every joint module's supervision
  interaction::InteractionParams interaction;  // the `interaction` section: every joint's base
  BusPlan bus;

  int n() const { return static_cast<int>(joints.size()); }
};

// The declaration tables of the lists above (ArmJoint, Situation and SineTerm
// rows point at their hand-declared members: whole numbers and the firmware's
// own SineTerm).
const control::ParamInfo<ArmConfig>* arm_param_table(size_t* count) noexcept;
const control::ParamInfo<ArmJoint>* arm_joint_param_table(size_t* count) noexcept;
const control::ParamInfo<BusPlan>* bus_param_table(size_t* count) noexcept;
const control::ParamInfo<Situation>* situation_param_table(size_t* count) noexcept;
const control::ParamInfo<control::SineTerm>* sine_term_param_table(size_t* count) noexcept;

// Joint i's (0-based) desired trajectory in a situation: the situation's
// trajectory_of_joint, scaled. The simulator (for metrics) and the joint's
// firmware (to track it) both build it here, so they cannot disagree.
control::SineTrajectory joint_trajectory(const ArmConfig& arm, const Situation& sit, int i);

// The firmware configuration of joint i (0-based) for a situation: what
// mrm-joint runs and what the in-process bench runs.
module::JointModuleConfig joint_module_config(const ArmConfig& arm, const Situation& sit, int i,
                                              control::ControllerKind kind);

}  // namespace mrm::arm
