// SPDX-License-Identifier: Apache-2.0
// Where a bus run's files go: a work folder in the output folder, holding every
// process's log and stats, the joints' telemetry and one recording per bus,
// kept when the run warned of anything (the evidence).
#pragma once

#include <string>
#include <vector>

#include "lab/bus_run.h"

namespace mrm::lab {

struct BusRunFiles {
  std::string tag;   // <situation>_<controller>: the CSV's name
  std::string work;  // <out_dir>/.bus_<tag>
  // The whole bus, recorded (candump format) so that `mrm-trace resim` can
  // replay each joint when a run differs; MRM_LAB_CANDUMP=0 turns it off.
  bool record = true;
  std::vector<std::string> bus_logs;  // one recording per bus: bus.log, bus2.log, ...
  std::string all_ifaces;             // every bus, comma-separated (--can of mrm-sim, mrm-master)

  std::string record_log(size_t bus) const;      // the recorder's own log
  std::string joint_telemetry(int joint) const;  // 1-based: jointN.csv
  std::string joint_log(int joint) const;        // jointN.log
};

BusRunFiles bus_run_files(const BusRunSpec& spec);

}  // namespace mrm::lab
