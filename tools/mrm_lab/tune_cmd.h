// SPDX-License-Identifier: Apache-2.0
// mrm-lab tune: the gains of identified modules (identify/tuning.h) written
// as a conditions file, the margins they keep printed; with --check, the
// margins of a conditions file as it is.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace mrm::lab {

struct TuneOptions {
  std::string config, identified, out;
  std::string check;  // a conditions file to check as it is
};

CLI::App* add_tune_command(CLI::App* app, TuneOptions* o);
// 0; 1 when the margins are not kept; 2 on bad input.
int run_tune(const TuneOptions& o);

}  // namespace mrm::lab
