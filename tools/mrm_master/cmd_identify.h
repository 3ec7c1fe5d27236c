// SPDX-License-Identifier: Apache-2.0
// mrm-master identify: the identification run on a real bus. The master
// waits for every joint's boot-up (each in pre-operational, started with the
// same --identify-* limits: mrm-joint), clocks the bus in lock-step (SYNC
// k+1 once every joint's COMMAND for k is in), tells every joint to enter
// its identification mode (NMT enter_identification, after the joints have
// sampled, at the cycle the in-process run does), shows the progress from
// the joints' STATUS frames, and records every frame in candump format on
// the SYNC clock (k x period, as mrm-lab identify does) for `mrm-trace
// identify`. At the end every joint is sent back to pre-operational.
#pragma once

#include <string>

#include "firmware/module/identification_params.h"

namespace CLI {
class App;
}

namespace mrm::master {

struct IdentifyArgs {
  std::string iface, config, out = "identification.log";
  module::IdentificationParams limits;
  double boot_timeout = 10.0, lockstep_timeout = 2.0;
  bool quiet = false;
};

CLI::App* add_identify_command(CLI::App* app, IdentifyArgs* a);
// 0; 1 a joint refused the mode or left its limits; 2 bad input; 3 CAN; 4 a
// joint never booted or stopped answering.
int cmd_identify(const IdentifyArgs& a);

}  // namespace mrm::master
