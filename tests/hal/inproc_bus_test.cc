// SPDX-License-Identifier: Apache-2.0
#include "tests/support/inproc_bus.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "hal/can_error.h"
#include "hal/sync_clock.h"

namespace mrm {
namespace {

using std::chrono::milliseconds;
using std::chrono::steady_clock;
constexpr int64_t kMs = 1000000;

CanFrame frame(uint32_t id, uint8_t len = 2, uint8_t flags = 0) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.flags = flags;
  // len may exceed the payload (frames the wire cannot carry): fill what exists.
  for (size_t i = 0; i < len && i < sizeof f.data; ++i) f.data[i] = static_cast<uint8_t>(id + i);
  return f;
}

TEST(InprocBus, FrameReachesEveryOtherPortButNotTheSender) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  auto c = bus.attach();
  ASSERT_EQ(a->hrt_send(frame(0x123)), CanTxResult::kOk);
  RxFrame rx;
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x123u);
  EXPECT_EQ(rx.frame.len, 2);
  EXPECT_EQ(rx.frame.data[1], 0x24);
  ASSERT_EQ(c->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x123u);
  EXPECT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kTimeout);
  EXPECT_EQ(a->counters().tx_frames, 1u);
  EXPECT_EQ(b->counters().rx_frames, 1u);
  EXPECT_EQ(bus.frames_sent(), 1u);
}

TEST(InprocBus, KeepsOrderAndFlags) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  ASSERT_EQ(a->hrt_send(frame(0x1ABCDEF0, 8, CanFrame::kFlagExtended)), CanTxResult::kOk);
  ASSERT_EQ(a->hrt_send(frame(0x10, 64, CanFrame::kFlagFd | CanFrame::kFlagBrs)), CanTxResult::kOk);
  ASSERT_EQ(a->hrt_send(frame(0x11, 0, CanFrame::kFlagRemote)), CanTxResult::kOk);
  RxFrame rx;
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x1ABCDEF0u);
  EXPECT_EQ(rx.frame.flags, CanFrame::kFlagExtended);
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.len, 64);
  EXPECT_EQ(rx.frame.flags, CanFrame::kFlagFd | CanFrame::kFlagBrs);
  EXPECT_EQ(rx.frame.data[63], static_cast<uint8_t>(0x10 + 63));
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.flags, CanFrame::kFlagRemote);
}

TEST(InprocBus, RejectsFramesTheWireCannotCarry) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  EXPECT_EQ(a->hrt_send(frame(0x800)), CanTxResult::kError);   // 12 bits without kFlagExtended
  EXPECT_EQ(a->hrt_send(frame(0x1, 9)), CanTxResult::kError);  // 9 bytes classic
  EXPECT_EQ(a->hrt_send(frame(0x1, 65, CanFrame::kFlagFd)), CanTxResult::kError);
  EXPECT_EQ(a->hrt_send(frame(0x1, 8, CanFrame::kFlagFd | CanFrame::kFlagRemote)),
            CanTxResult::kError);
  EXPECT_EQ(a->counters().tx_errors, 4u);
  RxFrame rx;
  EXPECT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kTimeout);
}

TEST(InprocBus, FiltersMatchIdMaskAndFormat) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  const CanFilter filters[] = {
      {0x100, 0x7F0, false},          // standard 0x100..0x10F
      {0x18FF0000, 0x1FFF0000, true}  // extended 0x18FFxxxx
  };
  ASSERT_TRUE(b->set_filters(filters, 2));
  a->hrt_send(frame(0x105));
  a->hrt_send(frame(0x205));
  a->hrt_send(frame(0x10F));
  a->hrt_send(frame(0x105, 2, CanFrame::kFlagExtended));  // right id, wrong format
  a->hrt_send(frame(0x18FF1234, 2, CanFrame::kFlagExtended));
  RxFrame rx;
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x105u);
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x10Fu);
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x18FF1234u);
  EXPECT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kTimeout);
}

TEST(InprocBus, NoFiltersReceivesNoDataButStillErrorFrames) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  ASSERT_TRUE(b->set_filters(nullptr, 0));
  a->hrt_send(frame(0x1));
  RxFrame rx;
  EXPECT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kTimeout);
  bus.inject(make_state_error_frame(CanBusState::kErrorActive, CanBusState::kErrorWarning));
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_TRUE(rx.frame.flags & CanFrame::kFlagError);
  EXPECT_FALSE(b->set_filters(nullptr, 513));
}

TEST(InprocBus, FullQueueDropsAndCountsOverflow) {
  InprocBus bus;
  auto a = bus.attach();
  InprocPortOptions small;
  small.queue_capacity = 4;
  auto b = bus.attach(small);
  for (uint32_t i = 0; i < 10; ++i) ASSERT_EQ(a->hrt_send(frame(i)), CanTxResult::kOk);
  RxFrame rx;
  for (uint32_t i = 0; i < 4; ++i) {
    ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
    EXPECT_EQ(rx.frame.id, i);  // the oldest frames survive, as in a socket buffer
  }
  EXPECT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kTimeout);
  EXPECT_EQ(b->counters().rx_overflow, 6u);
  EXPECT_EQ(b->counters().rx_frames, 4u);
  // The queue works again once drained.
  a->hrt_send(frame(0x77));
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x77u);
}

TEST(InprocBus, ReceiveWaitsForTheTimeout) {
  InprocBus bus;
  auto a = bus.attach();
  RxFrame rx;
  const auto t0 = steady_clock::now();
  EXPECT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kTimeout);
  EXPECT_EQ(a->hrt_receive(&rx, -1), CanRxResult::kTimeout);
  EXPECT_LT(steady_clock::now() - t0, milliseconds(10));
  const auto t1 = steady_clock::now();
  EXPECT_EQ(a->hrt_receive(&rx, 30 * kMs), CanRxResult::kTimeout);
  const auto waited = steady_clock::now() - t1;
  EXPECT_GE(waited, milliseconds(30));
  EXPECT_LT(waited, milliseconds(1000));
}

TEST(InprocBus, ReceiveWakesWhenAnotherThreadSends) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  std::thread sender([&] {
    // Not a synchronisation: the receiver is most likely blocked by then, so
    // the wake-up is what is measured (sent earlier, the test still holds).
    std::this_thread::sleep_for(milliseconds(20));
    a->hrt_send(frame(0x42));
  });
  RxFrame rx;
  const auto t0 = steady_clock::now();
  const CanRxResult r = b->hrt_receive(&rx, 5000 * kMs);
  const auto waited = steady_clock::now() - t0;
  sender.join();
  ASSERT_EQ(r, CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x42u);
  EXPECT_LT(waited, milliseconds(2000));
}

TEST(InprocBus, DropNextLosesFramesOnTheWire) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  bus.drop_next(2);
  EXPECT_EQ(a->hrt_send(frame(1)), CanTxResult::kOk);
  EXPECT_EQ(a->hrt_send(frame(2)), CanTxResult::kOk);
  EXPECT_EQ(a->hrt_send(frame(3)), CanTxResult::kOk);
  RxFrame rx;
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 3u);
  EXPECT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kTimeout);
  EXPECT_EQ(a->counters().tx_frames, 3u);
  EXPECT_EQ(bus.frames_dropped(), 2u);
  EXPECT_EQ(bus.frames_sent(), 3u);
}

TEST(InprocBus, ForcedTxQueueFull) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  ASSERT_TRUE(bus.set_tx_queue_full(a.get(), true));
  EXPECT_EQ(a->hrt_send(frame(1)), CanTxResult::kQueueFull);
  EXPECT_EQ(a->hrt_send(frame(2)), CanTxResult::kQueueFull);
  EXPECT_EQ(b->hrt_send(frame(3)), CanTxResult::kOk);  // only a's queue is full
  EXPECT_EQ(a->counters().tx_queue_full, 2u);
  EXPECT_EQ(a->counters().tx_frames, 0u);
  ASSERT_TRUE(bus.set_tx_queue_full(a.get(), false));
  EXPECT_EQ(a->hrt_send(frame(4)), CanTxResult::kOk);
  RxFrame rx;
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 4u);
}

TEST(InprocBus, BusOffBlocksSendingAndIsReportedAsErrorFrame) {
  InprocBus bus;
  auto a = bus.attach();
  auto b = bus.attach();
  ASSERT_TRUE(bus.set_bus_state(a.get(), CanBusState::kErrorPassive));
  ASSERT_TRUE(bus.set_bus_state(a.get(), CanBusState::kBusOff));
  EXPECT_EQ(a->hrt_bus_state(), CanBusState::kBusOff);
  EXPECT_EQ(b->hrt_bus_state(), CanBusState::kErrorActive);
  EXPECT_EQ(a->hrt_send(frame(1)), CanTxResult::kError);
  EXPECT_EQ(a->counters().tx_errors, 1u);
  EXPECT_EQ(a->counters().bus_off, 1u);

  RxFrame rx;
  ASSERT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_TRUE(rx.frame.flags & CanFrame::kFlagError);
  EXPECT_EQ(rx.frame.id, kCanErrCrtl);
  EXPECT_EQ(a->hrt_bus_state(), CanBusState::kBusOff);  // reading old reports does not rewind
  ASSERT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, kCanErrBusOff);
  EXPECT_EQ(a->counters().error_frames, 2u);
  EXPECT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kTimeout);  // another node's controller

  ASSERT_TRUE(bus.set_bus_state(a.get(), CanBusState::kErrorActive));
  ASSERT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, kCanErrRestarted);
  EXPECT_EQ(a->hrt_send(frame(1)), CanTxResult::kOk);
  EXPECT_EQ(a->counters().bus_off, 1u);
}

TEST(InprocBus, BusStateForAllPortsAndWithoutErrorFrames) {
  InprocBus bus;
  InprocPortOptions quiet;
  quiet.error_frames = false;
  auto a = bus.attach();
  auto b = bus.attach(quiet);
  ASSERT_TRUE(bus.set_bus_state(nullptr, CanBusState::kErrorWarning));
  EXPECT_EQ(a->hrt_bus_state(), CanBusState::kErrorWarning);
  EXPECT_EQ(b->hrt_bus_state(), CanBusState::kErrorWarning);
  RxFrame rx;
  EXPECT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kTimeout);
}

TEST(InprocBus, InjectedErrorFramesAreDecoded) {
  InprocBus bus;
  auto a = bus.attach();
  bus.inject(make_state_error_frame(CanBusState::kErrorActive, CanBusState::kBusOff));
  EXPECT_EQ(a->hrt_bus_state(), CanBusState::kErrorActive);  // not read yet, as on SocketCAN
  RxFrame rx;
  ASSERT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(a->hrt_bus_state(), CanBusState::kBusOff);
  EXPECT_EQ(a->counters().bus_off, 1u);
  EXPECT_EQ(a->counters().error_frames, 1u);
  EXPECT_EQ(a->counters().rx_frames, 0u);
}

TEST(InprocBus, UnknownPortIsRefused) {
  InprocBus bus;
  InprocBus other;
  auto foreign = other.attach();
  EXPECT_FALSE(bus.set_tx_queue_full(foreign.get(), true));
  EXPECT_FALSE(bus.set_bus_state(foreign.get(), CanBusState::kBusOff));
}

TEST(InprocBus, TimestampsComeFromTheGivenClock) {
  SyncClock clock(1000);
  InprocBus bus(&clock);
  auto a = bus.attach();
  auto b = bus.attach();
  clock.on_sync();
  a->hrt_send(frame(1));
  clock.on_sync();
  a->hrt_send(frame(2));
  RxFrame rx;
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.timestamp_ns, 1000);
  ASSERT_EQ(b->hrt_receive(&rx, 0), CanRxResult::kFrame);
  EXPECT_EQ(rx.timestamp_ns, 2000);
}

TEST(InprocBus, PortsMayOutliveTheBusAndDetachOnDestruction) {
  std::unique_ptr<CanPort> a;
  {
    InprocBus bus;
    a = bus.attach();
    { auto b = bus.attach(); }  // b detached: sending must not touch it
    EXPECT_EQ(a->hrt_send(frame(1)), CanTxResult::kOk);
  }
  EXPECT_EQ(a->hrt_send(frame(2)), CanTxResult::kOk);
  RxFrame rx;
  EXPECT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kTimeout);
}

}  // namespace
}  // namespace mrm
