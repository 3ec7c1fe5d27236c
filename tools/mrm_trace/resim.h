// Offline re-run of one joint's firmware over a recorded trace: a regression
// check of a firmware change against a recorded run. module::JointModule with
// sim::joint_module_config is fed the recorded frames mrm-joint would have
// received (its kernel filters pass NMT, SYNC and its own SENSOR) in order,
// and driven like tools/mrm_joint/lockstep_driver.cc drives it; the
// log's timestamps stand in for the driver's clock (sensor deadline, SYNC
// timeout). Its COMMAND frames are compared, byte for byte and in order, with
// the COMMAND frames of that joint in the log.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "firmware/control/joint_controller.h"
#include "sim_bus/bench_config.h"

namespace mrm::trace {

struct ResimSpec {
  const sim::BenchConfig* bench = nullptr;
  const sim::Situation* situation = nullptr;
  control::ControllerKind controller = control::ControllerKind::kAdrc;
  int joint = 1;             // 1-based
  bool model_driver = true;  // sensor deadline from the log's order, SYNC timeout from its stamps
  int max_listed = 10;       // differences printed in full
};

struct ResimResult {
  bool ok = true;  // the trace was readable (else error)
  std::string error;
  uint64_t input_frames = 0;      // frames fed to the module
  uint64_t recorded = 0;          // COMMAND frames of the joint in the log
  uint64_t produced = 0;          // COMMAND frames the module sent
  uint64_t differing = 0;         // positions where the frames differ (incl. missing/extra)
  int64_t first_diff_cycle = -1;  // SYNC counter of the first difference (-1: none)
  int first_diff_line = 0;        // its line in the log (0: a produced frame has no recorded one)
  double max_abs_dtau_nm = 0.0;   // over the compared pairs
  std::string listing;            // the first differences, one per line
  bool identical() const { return ok && differing == 0; }
};

ResimResult resim(std::string_view log_text, const ResimSpec& spec);

}  // namespace mrm::trace
