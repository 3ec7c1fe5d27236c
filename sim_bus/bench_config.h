// SPDX-License-Identifier: Apache-2.0
// A whole bench as loaded from config/: the arm (arm_config.h: bus, joints,
// controllers, safety, the situations' tasks) plus what only a simulation
// has: the plant, its sensors, the simulated amplifier, and each situation's
// human contacts (Table 2). Plain data; bench_config/ fills and validates it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "arm_config/arm_config.h"
#include "sim_bus/disturbance.h"
#include "sim_bus/plant_params.h"

namespace mrm::sim {

using arm::BusPlan;
using arm::BusSegment;
using arm::joint_module_config;
using arm::joint_trajectory;
using arm::Situation;
using JointBench = arm::ArmJoint;

// The human contacts of one situation, at Table 2's bounds.
struct Contacts {
  std::vector<HandshakeSpec> handshakes;
  std::vector<PulseTrainSpec> pulses;
  std::vector<PushSpec> pushes;  // no Table 2 shape: randomised situations only
};

struct BenchConfig : arm::ArmConfig {
  PlantParams plant;
  uint32_t amplifier_watchdog_cycles = 5;    // simulated amplifier: no command -> zero torque
  std::map<std::string, Contacts> contacts;  // by situation name

  // A situation without an entry (a bench built in code) has no contacts.
  const Contacts& contacts_of(const Situation& sit) const {
    static const Contacts kNone;
    const auto it = contacts.find(sit.name);
    return it == contacts.end() ? kNone : it->second;
  }
};

static_assert(kMaxJoints == arm::kMaxJoints, "the plant holds every joint an arm may have");

}  // namespace mrm::sim
