// SPDX-License-Identifier: Apache-2.0
// Loads a bench (config/*.yaml) into sim::BenchConfig: the arm's part through
// arm_config's loader, the simulated plant, sensors, amplifier and each
// situation's contacts through its extension, and every joint's gains
// checked against the module family's margins. Every key is required (but
// joints[].axis, parallel unless given; plant.integrator, rk4), unknown keys
// are errors, values are range-checked; the error names the file and the key.
#pragma once

#include <string>

#include "sim_bus/bench_config.h"

namespace mrm::config {

struct LoadOptions {
  // Refuse gains that lose the loop's margins on some arm the module can be
  // built into (docs/loop-analysis.md). Off only for mrm-loop-analysis, which
  // must load such gains to show where they fail.
  bool family_margins = true;
  // A joint may lack its `controller:` section (the model estimates take
  // their defaults): for the identification run, which uses none of them.
  bool estimates_optional = false;
};

// On failure returns false and sets *error to "<file>: <key path>: <what>".
bool load_bench(const std::string& path, sim::BenchConfig* out, std::string* error,
                const LoadOptions& options = {});

// load_bench, then looks up `situation`. On failure returns nullptr with
// *error naming the file and key, or "--situation X: not a situation of FILE".
const sim::Situation* load_bench_situation(const std::string& path, const std::string& situation,
                                           sim::BenchConfig* out, std::string* error);

}  // namespace mrm::config
