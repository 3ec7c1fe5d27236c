// SPDX-License-Identifier: Apache-2.0
// Every parameter a bench file sets, as Markdown tables from the declaration
// tables (docs and `mrm-lab params`).
#pragma once

#include <string>

namespace mrm::config {

std::string joint_control_params_markdown();

}  // namespace mrm::config
