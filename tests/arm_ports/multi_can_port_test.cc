// SPDX-License-Identifier: Apache-2.0
// MultiCanPort (arm_ports/multi_can_port.h) over two in-process buses: node frames
// go to their node's bus, SYNC and NMT to every bus; a SYNC is taken once,
// when every bus has carried it; disagreeing copies are counted.
#include "arm_ports/multi_can_port.h"

#include <gtest/gtest.h>

#include <memory>

#include "firmware/protocol/codec.h"
#include "tests/support/inproc_bus.h"

namespace mrm {
namespace {

struct TwoBuses {
  InprocBus bus[2];
  std::unique_ptr<CanPort> side[2];  // the multi port's end of each bus
  std::unique_ptr<CanPort> peer[2];  // another node on each bus
  int8_t node_bus[MultiCanPort::kMaxNode + 1];
  std::unique_ptr<MultiCanPort> multi;
  TwoBuses() {
    for (int i = 0; i < 2; ++i) {
      side[i] = bus[i].attach();
      peer[i] = bus[i].attach();
    }
    for (int id = 0; id <= MultiCanPort::kMaxNode; ++id) node_bus[id] = -1;
    for (int id = 1; id <= 12; ++id) node_bus[id] = id <= 6 ? 0 : 1;
    CanPort* ports[2] = {side[0].get(), side[1].get()};
    multi = std::make_unique<MultiCanPort>(ports, nullptr, 2, node_bus);
  }
};

CanFrame sync(uint32_t k) {
  CanFrame f;
  encode_sync(SyncMsg{k}, &f, BusFormat::kFd);
  return f;
}
CanFrame command(uint8_t node) {
  CanFrame f;
  encode_command(node, CommandMsg{}, &f, BusFormat::kFd);
  return f;
}

TEST(MultiCanPort, NodeFramesGoToTheirBusAndArmFramesToEvery) {
  TwoBuses t;
  RxFrame rx;
  ASSERT_EQ(t.multi->hrt_send(command(3)), CanTxResult::kOk);
  ASSERT_EQ(t.peer[0]->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, command_id(3));
  EXPECT_EQ(t.peer[1]->hrt_receive(&rx, 0), CanRxResult::kTimeout);
  ASSERT_EQ(t.multi->hrt_send(command(9)), CanTxResult::kOk);
  EXPECT_EQ(t.peer[0]->hrt_receive(&rx, 0), CanRxResult::kTimeout);
  ASSERT_EQ(t.peer[1]->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, command_id(9));
  EXPECT_EQ(t.multi->hrt_send(command(13)), CanTxResult::kError);  // on no bus
  ASSERT_EQ(t.multi->hrt_send(sync(7)), CanTxResult::kOk);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(t.peer[i]->hrt_receive(&rx, 0), CanRxResult::kFrame) << i;
    SyncMsg m;
    ASSERT_EQ(decode_sync(rx.frame, &m, BusFormat::kFd), DecodeResult::kOk);
    EXPECT_EQ(m.counter, 7u);
  }
}

TEST(MultiCanPort, ASyncIsTakenOnceWhenEveryBusHasCarriedIt) {
  TwoBuses t;
  RxFrame rx;
  ASSERT_EQ(t.peer[0]->hrt_send(sync(1)), CanTxResult::kOk);
  EXPECT_EQ(t.multi->hrt_receive(&rx, 2'000'000), CanRxResult::kTimeout);  // bus 1 has not yet
  ASSERT_EQ(t.peer[1]->hrt_send(command(8)), CanTxResult::kOk);  // node frames pass at once
  ASSERT_EQ(t.multi->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, command_id(8));
  ASSERT_EQ(t.peer[1]->hrt_send(sync(1)), CanTxResult::kOk);
  ASSERT_EQ(t.multi->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, sync(1).id);
  EXPECT_EQ(t.multi->hrt_receive(&rx, 0), CanRxResult::kTimeout);  // once, not twice
  EXPECT_EQ(t.multi->broadcast_mismatches(), 0u);
}

TEST(MultiCanPort, DisagreeingCopiesAreCountedAndBusZeroWins) {
  TwoBuses t;
  RxFrame rx;
  ASSERT_EQ(t.peer[0]->hrt_send(sync(5)), CanTxResult::kOk);
  ASSERT_EQ(t.peer[1]->hrt_send(sync(6)), CanTxResult::kOk);
  ASSERT_EQ(t.multi->hrt_receive(&rx, 0), CanRxResult::kFrame);
  SyncMsg m;
  ASSERT_EQ(decode_sync(rx.frame, &m, BusFormat::kFd), DecodeResult::kOk);
  EXPECT_EQ(m.counter, 5u);
  EXPECT_EQ(t.multi->broadcast_mismatches(), 1u);
}

}  // namespace
}  // namespace mrm
