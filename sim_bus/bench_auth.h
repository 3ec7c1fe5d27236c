// SPDX-License-Identifier: Apache-2.0
// The simulated modules and bench master on an authenticated bus: the keys
// of the bench's record (bus.key_file, arm_config/key_file.h) given to the
// endpoint that signs SYNC, SENSOR and NMT and checks COMMAND.
#pragma once

#include <string>

#include "arm_config/arm_config.h"
#include "sim_bus/sim_endpoint.h"

namespace mrm::sim {

// False and *error (naming the key file) when a key is missing or refused.
bool enable_bench_auth(const arm::ArmConfig& bench, SimEndpoint* endpoint, std::string* error);

}  // namespace mrm::sim
