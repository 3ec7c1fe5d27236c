// SPDX-License-Identifier: Apache-2.0
// mrm-lab --bus: which interfaces a bench runs on, and whether its traffic
// fits them. `--bus vcan0,vcan1` names one interface per bus of the bench
// (bench file bus.buses, in order; a bench without buses is one bus); the
// bench's bus plan (trace/busload.h) at its rate, format and bit
// rates must stay within its bus.load_limit on every bus, or the run is
// refused (or, with --overload warn, run with a warning): on vcan, which has
// no bit rate, nothing else would show that the real bus is too small.
#pragma once

#include <string>
#include <vector>

#include "sim_bus/bench_config.h"

namespace mrm::lab {

enum class Overload { kRefuse, kWarn };

// Splits `arg` ("vcan0" or "vcan0,vcan1") into *ifaces, one per bus of the
// bench; false with *error when the count differs or a name is empty.
bool bench_interfaces(const sim::BenchConfig& bench, const std::string& arg,
                      std::vector<std::string>* ifaces, std::string* error);

// Prints the plan's warnings to stderr; false (refused) when a bus does not
// fit and `policy` is kRefuse.
bool bus_load_allowed(const sim::BenchConfig& bench, const std::string& config_path,
                      const std::vector<std::string>& ifaces, Overload policy);

}  // namespace mrm::lab
