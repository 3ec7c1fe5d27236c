// SPDX-License-Identifier: Apache-2.0
// The replay image's table of recorded joints, generated at build time by
// tools/mrm_mcu_vectors (mrm-mcu-vectors) from the golden traces (tests/data).
#pragma once

#include <cstdint>

#include "firmware/mcu/replay.h"

namespace mrm::mcu {

extern const ReplayRun kReplayRuns[];
extern const uint32_t kReplayRunCount;

}  // namespace mrm::mcu
