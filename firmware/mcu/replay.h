// SPDX-License-Identifier: Apache-2.0
// Replay of one joint's recorded frames through the joint module firmware,
// the same code on the host (tools/mrm_mcu_vectors checks a trace with it before
// writing the MCU's table) and on the Cortex-M7 (replay_main.cc in QEMU).
// The module gets what mrm-joint's kernel filters pass (NMT, SYNC, its own
// SENSOR) in the recorded order and runs each cycle as soon as it is ready
// (the lock-step driver without deadlines: the golden traces have none, and
// the host check refuses a trace that needs more). Every COMMAND it sends is
// compared, in order and bit for bit (id, length, data), with the recorded
// ones.
//
// Frame stream format (inputs and recorded commands): per frame one byte
// (length << 4 | id >> 8), one byte id & 0xff, then the data bytes. Standard
// 11-bit data frames only.
// No heap, no exceptions, no I/O: the caller reports.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/control/joint_params_check.h"
#include "firmware/module/joint_module.h"
#include "firmware/util/named_enum.h"

namespace mrm::mcu {

// One joint module's configuration as plain tables (the generated vectors).
struct ReplayConfig {
  uint8_t node;
  uint8_t kind;  // control::ControllerKind
  bool auto_start;
  const double* control;  // JointControlParams in joint_control_param_table() order
  uint16_t control_count;
  const double* safety;  // SafetyParams in safety_param_table() order
  uint16_t safety_count;
  const double* trajectory;  // amplitude, omega, phase per term (already scaled)
  uint8_t trajectory_terms;
};

// One recorded joint: its configuration, what it received, what it sent.
struct ReplayRun {
  const char* trace;  // the log's file name
  const char* controller;
  ReplayConfig config;
  const uint8_t* inputs;
  uint32_t input_bytes;
  const uint8_t* commands;
  uint32_t command_bytes;
};

// Why a configuration table cannot become a JointModuleConfig.
// clang-format off
#define MRM_REPLAY_CONFIG_ERRORS(C)                                                           \
  C(kNone, "ok")                                                                              \
  C(kControlCount, "controller parameter count differs from the firmware's table")           \
  C(kSafetyCount, "safety parameter count differs from the firmware's table")                \
  C(kKind, "unknown controller kind")                                                         \
  C(kTrajectory, "too many trajectory terms")                                                 \
  C(kParams, "controller parameters fail the firmware's check")
// clang-format on
MRM_NAMED_ENUM(ConfigError, MRM_REPLAY_CONFIG_ERRORS)

// Fills *out from c and checks it with the firmware's parameter check
// (control::check_joint_control); *check gets that check's result.
ConfigError make_config(const ReplayConfig& c, module::JointModuleConfig* out,
                        control::ParamCheck* check) noexcept;

// Optional per-cycle timing: ticks() reads a free-running up-counter; the
// replay adds the ticks spent in the module's calls (hrt_handle_frame, hrt_run_cycle)
// from one SYNC to the next and stores each cycle's sum in cycle_ticks.
struct ReplayTiming {
  uint32_t (*ticks)() = nullptr;
  uint32_t* cycle_ticks = nullptr;
  uint32_t capacity = 0;
  uint32_t cycles = 0;  // out: entries written
};

struct ReplayResult {
  bool well_formed = true;  // the streams decoded (else nothing is compared)
  uint32_t inputs = 0;      // frames fed to the module
  uint32_t recorded = 0;    // COMMAND frames in the recording
  uint32_t produced = 0;    // COMMAND frames the module sent
  uint32_t differing = 0;   // positions that differ, missing or extra ones included
  int32_t first_diff = -1;  // 0-based index of the first differing COMMAND
  uint8_t first_recorded[8] = {}, first_produced[8] = {};
  uint8_t first_recorded_len = 0, first_produced_len = 0;
  uint32_t held_cycles = 0, rejected_frames = 0, faults = 0;  // the module's counters
};

// mutate_command >= 0 flips bit 0 of the first data byte of that recorded
// COMMAND before comparing (the test that a changed frame is caught); -1: none.
// The JointModule lives in static storage (placement, no heap): one replay
// at a time.
ReplayResult replay(const ReplayRun& run, const module::JointModuleConfig& cfg,
                    int32_t mutate_command, ReplayTiming* timing) noexcept;

}  // namespace mrm::mcu
