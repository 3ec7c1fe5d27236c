// SPDX-License-Identifier: Apache-2.0
// mrm-master's lock-step loop (master/master_loops.h) under a babbling node
// from before its first SYNC, on a simulated bus with a simulated clock: a
// frame that fails its CRC on node 1's COMMAND id every 0.5 ms (cangen's
// kind, faster than the rows of tools/fault-matrix: at their 5 ms the old
// loop's waits ended without a frame now and then, by the frames' timing).
// The arm starts; and a node that never goes operational is refused after
// start_timeout_ns (kStartTimeout, the node named), where the babbler's
// frames kept every timeout from firing and the start sequence waited for
// good.
#include <gtest/gtest.h>

#include <atomic>
#include <deque>

#include "firmware/protocol/codec.h"
#include "master/master_loops.h"
#include "tests/master/node_frames.h"

namespace mrm::master {
namespace {

constexpr int64_t kMs = 1'000'000;
using test_frames::command;
using test_frames::heartbeat;
constexpr int64_t kGiveUpNs = 120'000 * kMs;  // simulated: the loop stalled

// Two nodes that answer every SYNC with a COMMAND 1 ms later and an NMT
// start with an operational heartbeat, unless `refuses_start`; a babbler.
class SimBus final : public CanPort, public Clock {
 public:
  SimBus(bool babble, uint8_t refuses_start, std::atomic<bool>* give_up)
      : babble_(babble), refuses_(refuses_start), give_up_(give_up) {
    push(0, heartbeat(1, NmtState::kPreOperational));
    push(0, heartbeat(2, NmtState::kPreOperational));
  }
  int64_t hrt_now_ns() noexcept override { return t_; }
  void hrt_sleep_until(int64_t deadline) noexcept override { advance(deadline); }
  CanTxResult hrt_send(const CanFrame& f) noexcept override {
    const FrameKind k = classify(f.id);
    if (k.type == MessageType::kSync) {
      SyncMsg s;
      if (decode_sync(f, &s) == DecodeResult::kOk) {
        for (uint8_t n = 1; n <= 2; ++n) push(t_ + kMs, command(n, s.counter));
      }
    }
    NmtMsg m;
    if (k.type == MessageType::kNmt && decode_nmt(f, &m) == DecodeResult::kOk &&
        m.command == NmtCommand::kStart) {
      for (uint8_t n = 1; n <= 2; ++n) {
        if ((m.node == 0 || m.node == n) && n != refuses_)
          push(t_ + kMs, heartbeat(n, NmtState::kOperational));
      }
    }
    return CanTxResult::kOk;
  }
  CanRxResult hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept override {
    const int64_t until = t_ + timeout_ns;
    const bool babble_first = babble_ && (q_.empty() || next_babble_ < q_.front().at);
    const int64_t at = babble_first ? next_babble_ : q_.empty() ? until + 1 : q_.front().at;
    if (at > until) {
      advance(until);
      return CanRxResult::kTimeout;
    }
    advance(at);
    if (babble_first) {
      out->frame = babble_frame();
      next_babble_ += kMs / 2;
      ++babbled;
    } else {
      out->frame = q_.front().f;
      q_.pop_front();
    }
    return CanRxResult::kFrame;
  }
  bool set_filters(const CanFilter*, size_t) noexcept override { return true; }
  CanBusState hrt_bus_state() const noexcept override { return CanBusState::kErrorActive; }
  CanCounters counters() const noexcept override { return {}; }
  uint64_t babbled = 0;

 private:
  struct Timed {
    int64_t at;
    CanFrame f;
  };
  void push(int64_t at, const CanFrame& f) { q_.push_back({at, f}); }
  void advance(int64_t to) {
    if (to > t_) t_ = to;
    if (t_ > kGiveUpNs) give_up_->store(true);
  }
  // Node 1's COMMAND id, a payload whose CRC fails (the master counts it).
  CanFrame babble_frame() {
    CanFrame f = command(1, static_cast<uint32_t>(babbled));
    f.data[f.len - 1] ^= 0x5A;
    return f;
  }
  bool babble_;
  uint8_t refuses_;
  std::atomic<bool>* give_up_;
  int64_t t_ = 0;
  int64_t next_babble_ = 0;
  std::deque<Timed> q_;
};

struct Outcome {
  LoopEnd end;
  MasterStats stats;
  Phase phase;
  MasterEvent::Kind halt_reason;
  uint8_t halt_node;
  bool gave_up;
  int64_t t_ns;
  uint64_t babbled;
  uint64_t bad_frames;
};

Outcome RunLockstep(bool babble, uint8_t refuses_start) {
  std::atomic<bool> give_up{false};
  SimBus bus(babble, refuses_start, &give_up);
  MasterOptions mo;
  mo.nodes = 2;
  mo.start_timeout_ns = 2'000 * kMs;
  EventRing events;
  BusMaster master(mo, &bus, &events);
  LoopOptions lo;
  lo.cycles = 50;
  lo.lockstep_timeout_ns = 3'000 * kMs;
  Outcome r{};
  r.end = hrt_run_lockstep_master(&master, &bus, &bus, lo, &give_up, &r.stats);
  r.phase = master.phase();
  r.halt_reason = master.halt_reason();
  r.halt_node = master.halt_node();
  r.gave_up = give_up.load();
  r.t_ns = bus.hrt_now_ns();
  r.babbled = bus.babbled;
  r.bad_frames = master.node(1).bad_frames;
  return r;
}

TEST(MasterUnderABabbler, TheArmStarts) {
  const Outcome r = RunLockstep(/*babble=*/true, /*refuses_start=*/0);
  EXPECT_FALSE(r.gave_up);
  EXPECT_EQ(r.end, LoopEnd::kDone);
  EXPECT_EQ(r.phase, Phase::kRunning);
  EXPECT_EQ(r.stats.syncs, 50u);
  EXPECT_GT(r.babbled, 0u);
  EXPECT_EQ(r.bad_frames, r.babbled);  // every babbled frame refused, none taken
}

// The reference: the same refusal on a quiet bus.
TEST(MasterUnderABabbler, AQuietBusRefusesANodeThatNeverStarts) {
  const Outcome r = RunLockstep(/*babble=*/false, /*refuses_start=*/1);
  EXPECT_FALSE(r.gave_up);
  EXPECT_EQ(r.end, LoopEnd::kDone);
  EXPECT_EQ(r.phase, Phase::kHalted);
  EXPECT_EQ(r.halt_reason, MasterEvent::kStartTimeout);
  EXPECT_EQ(r.halt_node, 1);
}

TEST(MasterUnderABabblerFromSync0, ANodeThatNeverStartsIsRefusedNotWaitedFor) {
  const Outcome r = RunLockstep(/*babble=*/true, /*refuses_start=*/1);
  EXPECT_FALSE(r.gave_up) << "the start sequence still waited after " << r.t_ns / kMs
                          << " ms simulated";
  EXPECT_EQ(r.end, LoopEnd::kDone);
  EXPECT_EQ(r.phase, Phase::kHalted);
  EXPECT_EQ(r.halt_reason, MasterEvent::kStartTimeout);
  EXPECT_EQ(r.halt_node, 1);
  EXPECT_EQ(r.stats.syncs, 50u);
  // Refused once the start timeout passed, not much later.
  EXPECT_LT(r.t_ns, 2'000 * kMs + 200 * kMs);
}

}  // namespace
}  // namespace mrm::master
