// SPDX-License-Identifier: Apache-2.0
// Writes the DBCs of the joint bus from the wire table: config/mrm.dbc
// (classic CAN) and config/mrm_fd.dbc (the same frames as CAN FD with BRS,
// lengths fd_dlc, Vector's VFrameFormat / CANFD_BRS attributes) and
// config/mrm_fd_auth.dbc (the same, authenticated: firmware/auth).
#pragma once

#include <string>

#include "firmware/protocol/wire_table.h"

namespace mrm::wire_gen {

// Joints 1..kDbcNodes are written out; the pattern continues to node 63.
constexpr int kDbcNodes = 6;

// authenticated: the FD frames of a bench with bus.authenticate on
// (config/mrm_fd_auth.dbc): auth_dlc and the fields the layout adds.
std::string dbc_text(wire::BusFormat fmt = wire::BusFormat::kClassic, bool authenticated = false);

}  // namespace mrm::wire_gen
