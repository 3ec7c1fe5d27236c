// SPDX-License-Identifier: Apache-2.0
// The sweep's picture, DIR/sweep.png, drawn by gnuplot from a summary: per
// situation, grouped bars (one group per bench, one bar per joint) of ADRC's
// quiet max|ev| with criterion (d)'s bound as a line; then a heat map of the
// baseline-sgn / ADRC ratio of the quiet max|ev| per bench, situation and
// joint, red below criterion (b)'s 3. Log scales: the benches span decades.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mrm::lab {

// Writes DIR/sweep.gp (the script, data inline, so it can be re-run or
// edited) and runs gnuplot on it. False with *error (gnuplot missing or failed).
bool write_sweep_plot(const nlohmann::json& summary, const std::string& dir, std::string* error);

// Runs gnuplot on a script file; false with *error (missing, or it failed).
bool run_gnuplot(const std::string& script, std::string* error);

}  // namespace mrm::lab
