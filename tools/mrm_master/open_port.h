// SPDX-License-Identifier: Apache-2.0
// The CAN interface of `mrm-master status` and `nmt` (run opens the bench's
// buses through arm_ports instead).
#pragma once

#include <memory>
#include <string>

#include "hal/socketcan_port.h"

namespace mrm::master {

// fd: CAN FD frames (bench bus.format fd, or --fd). Null, with the reason on
// stderr, when the interface cannot be opened.
std::unique_ptr<SocketCanPort> open_port(const std::string& iface, bool fd);

}  // namespace mrm::master
