// SPDX-License-Identifier: Apache-2.0
// What `mrm-trace identify` writes: each joint's `controller:` section as
// bench-file YAML (the keys of firmware/control/joint_params.h, with the
// confidence intervals and the other identified figures as comments), and a
// Markdown report with the fitted Stribeck curve and its residuals as
// pictures (gnuplot, as tools/plot-loop-analysis draws). Every file is
// written to a temporary name and renamed.
#pragma once

#include <string>
#include <vector>

#include "identify/identify_joint.h"

namespace mrm::identify {

// The YAML text: `joints:` with one `controller:` map per joint.
std::string controller_yaml(const std::vector<JointIdentification>& joints,
                            const std::string& source);

// Writes `text` to path.tmp and renames it; false with *error.
bool write_file(const std::string& path, const std::string& text, std::string* error);

// DIR/report.md, DIR/joint<N>_stribeck.dat, DIR/joint<N>_residuals.dat and,
// when gnuplot is on PATH, DIR/joint<N>_stribeck.png. false with *error.
bool write_report(const std::string& dir, const std::vector<JointIdentification>& joints,
                  const std::string& source, std::string* error);

}  // namespace mrm::identify
