// SPDX-License-Identifier: Apache-2.0
// The arm's bus(es) as one CanPort, for the programs that talk to every bus
// (mrm-master, mrm-sim): one SocketCanPort per interface and, for a bench
// with several buses (bench file bus.buses), a MultiCanPort that sends each
// node's frames on its bus and NMT / SYNC on every bus from one clock.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "arm_config/arm_config.h"
#include "arm_ports/multi_can_port.h"
#include "hal/socketcan_port.h"

namespace mrm::config {

struct ArmPorts {
  std::vector<std::unique_ptr<SocketCanPort>> sockets;  // one per bus, in bus.buses order
  std::unique_ptr<MultiCanPort> multi;                  // with more than one bus
  std::vector<std::string> interfaces;
  CanPort* port = nullptr;  // what the program talks through
};

// `can` is the command line's "vcan0" or "vcan0,vcan1" (one interface per bus,
// in the bench's order; "" = the bench's own interfaces). Opens them with
// `options` (fd_frames follows the bench's bus.format); false with *error.
bool open_arm_ports(const arm::ArmConfig& bench, const std::string& can, SocketCanOptions options,
                    ArmPorts* out, std::string* error);

}  // namespace mrm::config
