// SPDX-License-Identifier: Apache-2.0
// mrm-lab identify: the identification run in-process (lab/identify_run.h):
// every joint module in its identification mode inside the given limits, the
// bus recorded to DIR/identification.log for `mrm-trace identify`.
#pragma once

#include <string>

#include "firmware/module/identification_params.h"

namespace CLI {
class App;
}

namespace mrm::lab {

struct IdentifyOptions {
  std::string config, out = "identification";
  module::IdentificationParams limits;
  uint64_t seed = 1;
  bool quiet = false;
};

CLI::App* add_identify_command(CLI::App* app, IdentifyOptions* o);
// 0; 1 when a joint faulted or refused the mode; 2 on bad input.
int run_identify(const IdentifyOptions& o);

}  // namespace mrm::lab
