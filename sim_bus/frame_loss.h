// SPDX-License-Identifier: Apache-2.0
// Seeded random frame loss for the in-process runner: what netem's `loss P%`
// does to the bus bench (tools/fault-matrix), in a process and in seconds,
// so that a loss rate can be measured over many seeds and long windows.
// SYNC, SENSOR and COMMAND frames are lost independently, each kind with its
// own probability and its own random stream (changing one rate leaves the
// other kinds' pattern as it was), from a given SYNC counter on (the matrix's
// netem rows act from SYNC 20: a loss in the master's start sequence is not
// what they measure). Every lost frame is counted.
//
// What a lost frame means in the runner is what it means on the bus, where
// netem drops a frame for every receiver:
//   - SYNC: nobody opens the cycle; the simulated modules send no SENSOR and
//     run the period without a command (mrm-sim --modules-only's lost SYNC);
//   - SENSOR: the joint runs the cycle on held data;
//   - COMMAND: the amplifier closes the cycle without a command.
// Frames the runner never carries (heartbeat, STATUS, EMCY) are not drawn.
#pragma once

#include <cstdint>

#include "firmware/protocol/codec.h"
#include "sim_bus/random.h"

namespace mrm::sim {

struct FrameLossSpec {
  double sync = 0.0, sensor = 0.0, command = 0.0;  // probability a frame of the kind is lost
  uint64_t seed = 1;
  uint32_t from_cycle = 20;  // SYNC counter of the first cycle whose frames may be lost
  bool active() const { return sync > 0.0 || sensor > 0.0 || command > 0.0; }
};

struct FrameLossCounters {
  uint64_t syncs = 0, sensors = 0, commands = 0;  // frames lost, by kind
};

class FrameLoss {
 public:
  explicit FrameLoss(const FrameLossSpec& s)
      : s_(s), sync_(s.seed * 3 + 1), sensor_(s.seed * 3 + 2), command_(s.seed * 3 + 3) {}
  // The cycle whose frames are drawn next (its SYNC counter).
  void set_cycle(uint32_t cycle) { cycle_ = cycle; }
  bool lose_sync() { return draw(&sync_, s_.sync, &c_.syncs); }
  bool lose_sensor() { return draw(&sensor_, s_.sensor, &c_.sensors); }
  bool lose_command() { return draw(&command_, s_.command, &c_.commands); }
  const FrameLossCounters& counters() const { return c_; }

 private:
  bool draw(Random* r, double p, uint64_t* lost) {
    if (p <= 0.0 || cycle_ < s_.from_cycle) return false;
    if (r->uniform() >= p) return false;
    ++*lost;
    return true;
  }
  FrameLossSpec s_;
  Random sync_, sensor_, command_;
  uint32_t cycle_ = 0;
  FrameLossCounters c_;
};

// The simulated amplifier's side of the runner's bus: every frame a joint
// sends reaches `Receiver` (the SimEndpoint) unless it is a COMMAND the loss
// model loses.
template <typename Receiver>
class LossyLink {
 public:
  LossyLink(Receiver* r, FrameLoss* loss) : r_(r), loss_(loss) {}
  void hrt_on_frame(const CanFrame& f) noexcept {
    if (classify(f.id).type == MessageType::kCommand && loss_->lose_command()) return;
    r_->hrt_on_frame(f);
  }

 private:
  Receiver* r_;
  FrameLoss* loss_;
};

}  // namespace mrm::sim
