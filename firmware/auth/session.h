// SPDX-License-Identifier: Apache-2.0
// One node's side of the authenticated bus (a joint controller, or the
// module it drives): its own key and the master's, and the freshness it has
// accepted. The receiver's rules of PROTOCOL.md, "Authentication":
//   SYNC   (master's key): its (epoch, counter) above the last one taken;
//          a higher epoch is the master's next boot and is taken.
//   NMT    (node 0: master's key, else the node's): epoch not below the
//          taken one, and above it or a sequence above the last NMT's.
//   SENSOR, COMMAND, EMCY (the node's key): under the taken epoch and the
//          SYNC counter their Cycle byte stands for (the latest <= now).
// A frame that fails is not handed on; the caller counts it, and failures()
// tells when a run of them (n within m cycles) should raise an EMCY.
// HARD-REAL-TIME: the hrt_ calls allocate nothing; configure() may (mbedTLS
// sets up its key schedules).
#pragma once

#include <cstdint>

#include "firmware/auth/cmac.h"
#include "firmware/auth/secoc.h"

namespace mrm::auth {

struct Keys {
  uint8_t master[kKeyBytes] = {};
  uint8_t node[kKeyBytes] = {};
};

// N failures within a window of M cycles (from the first): one report per
// window, however many more fail in it.
class FailureRun {
 public:
  void configure(uint32_t frames, uint32_t window_cycles) noexcept {
    frames_ = frames;
    window_ = window_cycles;
  }
  // True on the window's N-th failure.
  bool hrt_fail(uint32_t now) noexcept;

 private:
  uint32_t frames_ = wire::kAuthFailFrames, window_ = wire::kAuthFailWindowCycles;
  uint32_t count_ = 0, start_ = 0;
};

class Session {
 public:
  // keys == nullptr: no valid key (every authenticated frame fails, so the
  // node never syncs nor starts: it stays in its safe state).
  void configure(const Keys* keys, uint32_t min_epoch) noexcept;
  uint32_t epoch() const noexcept { return epoch_; }

  // Each: true and *plain = the FD frame to decode; false = refused.
  bool hrt_accept_sync(const CanFrame& f, CanFrame* plain) noexcept;
  bool hrt_accept_nmt(const CanFrame& f, uint8_t own_node, CanFrame* plain) noexcept;
  bool hrt_accept_cycle_frame(const CanFrame& f, uint32_t now, CanFrame* plain) noexcept;

  // The node's own frames (SENSOR, COMMAND, EMCY) of the cycle with this
  // SYNC counter.
  bool hrt_protect(CanFrame* f, uint32_t counter) const noexcept {
    return auth::hrt_protect(f, node_, {epoch_, counter});
  }

 private:
  Cmac master_, node_;
  uint32_t epoch_ = 0;
  bool have_sync_ = false;
  uint32_t last_sync_ = 0;
  bool have_nmt_ = false;
  uint32_t last_nmt_ = 0;
};

// The Cycle byte a per-cycle frame (SENSOR, COMMAND, EMCY) carries; false
// for other frames.
bool cycle_byte_of(const CanFrame& f, uint8_t* cycle) noexcept;

}  // namespace mrm::auth
