// SPDX-License-Identifier: Apache-2.0
#include "lab/bus_run_files.h"

#include <cstdlib>

namespace mrm::lab {

BusRunFiles bus_run_files(const BusRunSpec& spec) {
  BusRunFiles f;
  f.tag = spec.situation + "_" + spec.controller;
  f.work = spec.out_dir + "/.bus_" + f.tag;
  const char* want_dump = std::getenv("MRM_LAB_CANDUMP");
  f.record = !(want_dump && std::string(want_dump) == "0");
  for (const std::string& i : spec.ifaces) f.all_ifaces += (f.all_ifaces.empty() ? "" : ",") + i;
  for (size_t b = 0; b < spec.ifaces.size(); ++b)
    f.bus_logs.push_back(f.work + (b == 0 ? "/bus.log" : "/bus" + std::to_string(b + 1) + ".log"));
  return f;
}

std::string BusRunFiles::record_log(size_t bus) const {
  return work + "/record" + (bus ? std::to_string(bus + 1) : "") + ".log";
}

std::string BusRunFiles::joint_telemetry(int joint) const {
  return work + "/joint" + std::to_string(joint) + ".csv";
}

std::string BusRunFiles::joint_log(int joint) const {
  return work + "/joint" + std::to_string(joint) + ".log";
}

}  // namespace mrm::lab
