// SPDX-License-Identifier: Apache-2.0
// Loads the arm's part of a configuration file (config/*.yaml) into
// arm::ArmConfig: the file names its conditions file (Table 1) and
// situations file (Table 2). Every key is required (but joints[].axis and
// the sine terms' phase_rad), unknown keys are errors, values are
// range-checked against their declaration tables; the error names the file
// and the key path. Nothing runs half-configured.
//
// A bench file also describes a simulated plant. The bench's loader
// (bench_config/) reads those keys through an ArmFileExtension; without one
// (mrm-joint, mrm-master) they are skipped by name (bench_only_keys), so a
// misspelt key is still an error.
#pragma once

#include <string>
#include <vector>

#include "arm_config/arm_config.h"
#include "arm_config/yaml_reader.h"

namespace mrm::config {

class ArmFileExtension {
 public:
  virtual ~ArmFileExtension() = default;
  // The `bench:` section's keys beyond the arm's.
  virtual void read_bench(MapReader& bench) = 0;
  // Top-level sections beyond the arm's, before the joints are read.
  virtual void read_top(MapReader& top) = 0;
  // joints[i]'s keys beyond the arm's; `module` holds the module's rotor and
  // gear as the arm read them.
  virtual void read_joint(size_t i, MapReader& joint,
                          const control::JointControlParams& module) = 0;
  // situations.<name>'s keys beyond the arm's.
  virtual void read_situation(const std::string& name, MapReader& situation) = 0;
  // A further check of one joint's controller: "" when it passes.
  virtual std::string check_controller(const control::JointControlParams& p) = 0;
  // A joint without a `controller:` section takes the table's defaults for
  // its model estimates (a bench about to be identified).
  virtual bool controller_estimates_optional() const { return false; }
};

// The keys of a bench file that only the bench reads, by section.
struct BenchOnlyKeys {
  std::vector<std::string> top, bench, joint, situation;
};
const BenchOnlyKeys& bench_only_keys();

// On failure returns false and sets *error to "<file>: <key path>: <what>".
// key_record false: an authenticated bench's bus.key_file (the master's
// record of every key) is resolved but not read (mrm-joint reads its own).
bool load_arm(const std::string& path, arm::ArmConfig* out, std::string* error,
              ArmFileExtension* extension = nullptr, bool key_record = true);

// load_arm, then looks up `situation`. On failure returns nullptr with *error
// naming the file and key, or "--situation X: not a situation of FILE".
const arm::Situation* load_arm_situation(const std::string& path, const std::string& situation,
                                         arm::ArmConfig* out, std::string* error,
                                         bool key_record = true);

// `situation` of a loaded configuration: nullptr with *error
// "--situation X: not a situation of FILE" when it has none of that name.
const arm::Situation* find_situation(const arm::ArmConfig& config, const std::string& situation,
                                     std::string* error);
// Prints "PROGRAM: <error>" on stderr when sit is nullptr; returns sit.
const arm::Situation* report_missing(const char* program, const arm::Situation* sit,
                                     const std::string& error);

// The firmware's own checks of one joint's controller (ranges and the law's
// cross-parameter rules): "" when valid.
std::string check_controller_params(const control::JointControlParams& p);

}  // namespace mrm::config
