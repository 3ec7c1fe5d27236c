// SPDX-License-Identifier: Apache-2.0
// What `--situation` and `--controller` select, shared by `mrm-lab run` and
// `mrm-lab sweep`: the situations in the paper's order, "all" expanded.
#pragma once

#include <string>
#include <vector>

#include "firmware/control/joint_controller.h"
#include "sim_bus/bench_config.h"

namespace mrm::lab {

// The bench's situations: delighting, sadness, fusion first (the paper's
// order), then any others by name.
std::vector<std::string> situation_order(const sim::BenchConfig& bench);

// "all" -> every one of `all`; anything else -> itself.
std::vector<std::string> expand_all(const std::string& value, const std::vector<std::string>& all);

// --controller VALUE -> the kinds; false with *error naming the flag.
bool parse_controllers(const std::string& value, std::vector<std::string>* names,
                       std::vector<control::ControllerKind>* kinds, std::string* error);

}  // namespace mrm::lab
