// SPDX-License-Identifier: Apache-2.0
// The golden traces as the replay image's table (firmware/mcu/replay_vectors.h):
// per trace and joint the joint module's configuration (parameter tables in
// the firmware's order, doubles as exact hex literals), the frames the joint
// received (NMT, SYNC, its SENSOR) and the COMMAND frames it sent, in the
// stream format of firmware/mcu/replay.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/mcu/replay.h"

namespace mrm::mcu_vectors {

struct JointVectors {
  std::string trace, controller;
  mcu::ReplayConfig config{};
  std::vector<double> control, safety, trajectory;  // backing of config's pointers
  std::vector<uint8_t> inputs, commands;
  mcu::ReplayRun run() const;  // points into this object
};

// Appends one frame to a stream (standard id, len <= 8).
void append_frame(std::vector<uint8_t>* stream, uint32_t id, const uint8_t* data, uint8_t len);

// The C++ source of the table.
std::string vectors_source(const std::vector<JointVectors>& runs, const std::string& origin);

}  // namespace mrm::mcu_vectors
