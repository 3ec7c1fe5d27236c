// Loads a bench (config/*.yaml) into sim::BenchConfig: the bench file names
// its conditions file (Table 1) and situations file (Table 2). Every key is
// required (but joints[].axis, parallel unless given; and the sine terms'
// phase_rad, 0), unknown keys are errors, values are range-checked; the error
// names the file and the key path. Nothing runs half-configured.
#pragma once

#include <string>

#include "sim_bus/bench_config.h"

namespace mrm::config {

struct LoadOptions {
  // Refuse gains that lose the loop's margins on some arm the module can be
  // built into (docs/loop-analysis.md). Off only for mrm-loop-analysis, which
  // must load such gains to show where they fail.
  bool family_margins = true;
};

// On failure returns false and sets *error to "<file>: <key path>: <what>".
bool load_bench(const std::string& path, sim::BenchConfig* out, std::string* error,
                const LoadOptions& options = {});

// load_bench, then looks up `situation`. On failure returns nullptr with
// *error naming the file and key, or "--situation X: not a situation of FILE".
const sim::Situation* load_bench_situation(const std::string& path, const std::string& situation,
                                           sim::BenchConfig* out, std::string* error);
// The same for a program's main: on failure prints "PROGRAM: <error>" on stderr.
const sim::Situation* load_bench_situation_or_report(const char* program, const std::string& path,
                                                     const std::string& situation,
                                                     sim::BenchConfig* out);

// Cross-parameter checks of one joint's controller (TSM exponent, discrete
// boundary-layer stability, observer bandwidth against the sample rate, and,
// with family_margins, the loop's margins over the module family).
// Returns an empty string when valid.
std::string validate_joint_control(const control::JointControlParams& p,
                                   bool family_margins = true);

// The parameter table as Markdown (for docs and `mrm-lab params`).
std::string joint_control_params_markdown();

}  // namespace mrm::config
