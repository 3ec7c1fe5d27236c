// SPDX-License-Identifier: Apache-2.0
// Offline re-run of one joint's firmware over a recorded trace: a regression
// check of a firmware change against a recorded run. module::JointModule with
// sim::joint_module_config is fed the recorded frames mrm-joint would have
// received (its kernel filters pass NMT, SYNC and its own SENSOR) in order,
// and driven like runtime/lockstep_driver.cc drives it. Its COMMAND
// and EMCY frames are compared, byte for byte and in order, with that joint's
// frames in the log, and its STATUS page 0 (drive state, fault, held and
// rejected counts) with the recorded STATUS frames.
//
// The driver model (what the live driver's clock did) is taken from the live
// joint's side of the log, never from the player's stamps alone: a recording
// of a joint that lags behind a fast player holds its COMMAND for cycle k long
// after SYNC k, and the 8-bit cycle byte of a late answer may equal a newer
// cycle's.
//  - Sensor deadline: the live joint ran a cycle on held data at its deadline
//    exactly when its answer to that cycle appears before the cycle's sample
//    while it had answered every earlier cycle (its answer count equals the
//    module's); the cycle is the module's full SYNC counter, not 8 bits.
//  - SYNC timeout: the live joint handled the latest SYNC no later than its
//    answer to it (minus the deadline for a held answer) and no earlier than
//    the SYNC's stamp. The timeout fires before a frame stamped at least
//    sync_timeout_s after that answer, or at the live joint's own sync_lost
//    EMCY once sync_timeout_s have passed since the SYNC's stamp.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "firmware/control/joint_controller.h"
#include "firmware/module/joint_module.h"
#include "sim_bus/bench_config.h"

namespace mrm::trace {

struct ResimSpec {
  const sim::BenchConfig* bench = nullptr;
  const sim::Situation* situation = nullptr;
  control::ControllerKind controller = control::ControllerKind::kAdrc;
  int joint = 1;             // 1-based
  bool model_driver = true;  // sensor deadline and SYNC timeout from the live joint's answers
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
  // The module's own counters at the end, and what the driver model did.
  module::ModuleCounters counters;
  uint64_t driver_held = 0;           // cycles run at the live joint's sensor deadline
  uint64_t driver_sync_timeouts = 0;  // SYNC timeouts modelled
  uint64_t driver_anomalies = 0;      // live actions no lock-step driver could have taken
  // What the recording shows of the joint's state, against the module's.
  uint64_t recorded_status = 0, produced_status = 0;  // STATUS page 0 frames
  uint64_t recorded_emcy = 0, produced_emcy = 0;
  uint64_t recorded_fault_emcy = 0;  // EMCY frames with a fault code (not "error reset")
  uint32_t recorded_last_held = 0, recorded_last_rejected = 0;  // last STATUS page 0 (<= 255)
  uint64_t status_differing = 0, emcy_differing = 0;
  bool identical() const {
    return ok && differing == 0 && status_differing == 0 && emcy_differing == 0 &&
           driver_anomalies == 0;
  }
};

ResimResult resim(std::string_view log_text, const ResimSpec& spec);

}  // namespace mrm::trace
