// SPDX-License-Identifier: Apache-2.0
// The replay table without traces: the image for the firmware's size figures
// (the same code as the replay image, none of the recorded frames).
#include "firmware/mcu/replay_vectors.h"

namespace mrm::mcu {

const ReplayRun kReplayRuns[1] = {};
const uint32_t kReplayRunCount = 0;

}  // namespace mrm::mcu
