// SPDX-License-Identifier: Apache-2.0
// SocketCanPort against a real CAN interface: MRM_CAN_IFACE, or vcan0. Skips (with the
// reason) where the kernel has no CAN or the interface is missing; ctest runs it again
// inside user-mode Linux through tools/with-vcan, where vcan0 exists.
//
// Inside UML a frame takes ~100 us and wake-ups jitter by milliseconds, so the timing
// assertions here are loose bounds, not latency measurements.
#include <gtest/gtest.h>
#include <time.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "hal/can_error.h"
#include "hal/socketcan_port.h"

namespace mrm {
namespace {

constexpr int64_t kMs = 1000000;
constexpr int64_t kWait = 2000 * kMs;  // generous: UML can stall for milliseconds

std::string iface() {
  const char* env = std::getenv("MRM_CAN_IFACE");
  return env && *env ? env : "vcan0";
}

int64_t clock_ns(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

CanFrame frame(uint32_t id, uint8_t len = 8, uint8_t flags = 0) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.flags = flags;
  for (uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<uint8_t>(0xA0 + i);
  return f;
}

class SocketCan : public ::testing::Test {
 protected:
  // Opens a port or skips the test with open()'s message (no CAN, no interface).
  std::unique_ptr<SocketCanPort> open_or_skip(const SocketCanOptions& options = {}) {
    std::string error;
    auto port = SocketCanPort::open(iface().c_str(), options, &error);
    if (!port) skip_reason_ = error;
    return port;
  }
  std::string skip_reason_;
};

// Declares `var` as a port opened with `options`, or skips the test.
#define OPEN_WITH_OR_SKIP(var, options) \
  auto var = open_or_skip(options);     \
  if (!var) GTEST_SKIP() << "no CAN here: " << skip_reason_
#define OPEN_OR_SKIP(var) OPEN_WITH_OR_SKIP(var, SocketCanOptions{})

// Receives the next frame whose id is `id` (other traffic on a shared bus is skipped).
CanRxResult receive_id(SocketCanPort& port, uint32_t id, RxFrame* rx, int64_t timeout = kWait) {
  for (int i = 0; i < 1000; ++i) {
    const CanRxResult r = port.hrt_receive(rx, timeout);
    if (r != CanRxResult::kFrame || rx->frame.id == id) return r;
  }
  return CanRxResult::kTimeout;
}

TEST_F(SocketCan, SendsAndReceivesClassicFrames) {
  OPEN_OR_SKIP(a);
  OPEN_OR_SKIP(b);
  EXPECT_GE(a->fd(), 0);
  EXPECT_EQ(a->ifname(), iface());
  ASSERT_EQ(a->hrt_send(frame(0x123, 8)), CanTxResult::kOk);
  ASSERT_EQ(a->hrt_send(frame(0x1ABCDE01, 4, CanFrame::kFlagExtended)), CanTxResult::kOk);
  ASSERT_EQ(a->hrt_send(frame(0x124, 0, CanFrame::kFlagRemote)), CanTxResult::kOk);
  RxFrame rx;
  ASSERT_EQ(receive_id(*b, 0x123, &rx), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.len, 8);
  EXPECT_EQ(rx.frame.flags, 0);
  EXPECT_EQ(rx.frame.data[7], 0xA7);
  ASSERT_EQ(receive_id(*b, 0x1ABCDE01, &rx), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.flags, CanFrame::kFlagExtended);
  EXPECT_EQ(rx.frame.len, 4);
  ASSERT_EQ(receive_id(*b, 0x124, &rx), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.flags, CanFrame::kFlagRemote);
  EXPECT_EQ(a->counters().tx_frames, 3u);
  EXPECT_GE(b->counters().rx_frames, 3u);
}

TEST_F(SocketCan, SenderDoesNotHearItselfUnlessAsked) {
  SocketCanOptions own;
  own.receive_own_messages = true;
  OPEN_OR_SKIP(a);
  OPEN_WITH_OR_SKIP(echo, own);
  ASSERT_EQ(a->hrt_send(frame(0x201)), CanTxResult::kOk);
  ASSERT_EQ(echo->hrt_send(frame(0x202)), CanTxResult::kOk);
  RxFrame rx;
  ASSERT_EQ(receive_id(*echo, 0x202, &rx), CanRxResult::kFrame);  // its own frame
  ASSERT_EQ(receive_id(*a, 0x202, &rx), CanRxResult::kFrame);
  EXPECT_EQ(receive_id(*a, 0x201, &rx, 100 * kMs), CanRxResult::kTimeout);
}

TEST_F(SocketCan, TimestampsAreKernelRealtimeAndMonotoneIsh) {
  OPEN_OR_SKIP(a);
  OPEN_OR_SKIP(b);
  const int64_t before = clock_ns(CLOCK_REALTIME);
  int64_t last = 0;
  for (uint32_t i = 0; i < 20; ++i) {
    ASSERT_EQ(a->hrt_send(frame(0x300 + i, 1)), CanTxResult::kOk);
    RxFrame rx;
    ASSERT_EQ(receive_id(*b, 0x300 + i, &rx), CanRxResult::kFrame);
    EXPECT_NE(rx.timestamp_ns, 0);
    EXPECT_GE(rx.timestamp_ns, last) << "frame " << i;
    last = rx.timestamp_ns;
  }
  const int64_t after = clock_ns(CLOCK_REALTIME);
  // SO_TIMESTAMPNS stamps on CLOCK_REALTIME (allow 1 s for clock steps on a shared host).
  EXPECT_GE(last, before - 1000 * kMs);
  EXPECT_LE(last, after + 1000 * kMs);
}

TEST_F(SocketCan, FiltersSelectIdsAndZeroFiltersSelectNothing) {
  OPEN_OR_SKIP(a);
  OPEN_OR_SKIP(b);
  OPEN_OR_SKIP(none);
  const CanFilter filters[] = {{0x100, 0x7F0, false}, {0x18FF0000, 0x1FFF0000, true}};
  ASSERT_TRUE(b->set_filters(filters, 2));
  ASSERT_TRUE(none->set_filters(nullptr, 0));
  EXPECT_FALSE(b->set_filters(filters, SocketCanPort::kMaxFilters + 1));
  a->hrt_send(frame(0x105));
  a->hrt_send(frame(0x205));
  a->hrt_send(frame(0x105, 8, CanFrame::kFlagExtended));  // right bits, wrong format
  a->hrt_send(frame(0x18FF1234, 8, CanFrame::kFlagExtended));
  a->hrt_send(frame(0x10F));
  RxFrame rx;
  ASSERT_EQ(b->hrt_receive(&rx, kWait), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x105u);
  EXPECT_EQ(rx.frame.flags, 0);
  ASSERT_EQ(b->hrt_receive(&rx, kWait), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x18FF1234u);
  ASSERT_EQ(b->hrt_receive(&rx, kWait), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x10Fu);
  EXPECT_EQ(b->hrt_receive(&rx, 50 * kMs), CanRxResult::kTimeout);
  EXPECT_EQ(none->hrt_receive(&rx, 50 * kMs), CanRxResult::kTimeout);
}

TEST_F(SocketCan, FdFramesOnFdSocketsOnly) {
  SocketCanOptions fd;
  fd.fd_frames = true;
  OPEN_OR_SKIP(classic);
  if (classic->mtu() < 72) GTEST_SKIP() << iface() << " is not CAN FD capable";
  OPEN_WITH_OR_SKIP(a, fd);
  OPEN_WITH_OR_SKIP(b, fd);
  EXPECT_EQ(classic->hrt_send(frame(0x400, 12, CanFrame::kFlagFd)), CanTxResult::kError);
  EXPECT_EQ(a->hrt_send(frame(0x400, 9)), CanTxResult::kError);  // > 8 bytes needs kFlagFd
  EXPECT_EQ(a->counters().tx_errors, 1u);
  ASSERT_EQ(a->hrt_send(frame(0x401, 64, CanFrame::kFlagFd | CanFrame::kFlagBrs)),
            CanTxResult::kOk);
  ASSERT_EQ(a->hrt_send(frame(0x402, 8)), CanTxResult::kOk);  // classic on an FD socket
  ASSERT_EQ(a->hrt_send(frame(0x403, 12, CanFrame::kFlagFd)), CanTxResult::kOk);
  RxFrame rx;
  ASSERT_EQ(receive_id(*b, 0x401, &rx), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.len, 64);
  EXPECT_EQ(rx.frame.flags, CanFrame::kFlagFd | CanFrame::kFlagBrs);
  EXPECT_EQ(rx.frame.data[63], static_cast<uint8_t>(0xA0 + 63));
  ASSERT_EQ(receive_id(*b, 0x402, &rx), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.flags, 0);  // told apart by the 16-byte read
  ASSERT_EQ(receive_id(*b, 0x403, &rx), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.flags, CanFrame::kFlagFd);
  EXPECT_EQ(rx.frame.len, 12);
  // The classic socket saw only the classic frame: the kernel keeps FD frames from it.
  ASSERT_EQ(classic->hrt_receive(&rx, kWait), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, 0x402u);
  EXPECT_EQ(classic->hrt_receive(&rx, 50 * kMs), CanRxResult::kTimeout);
}

TEST_F(SocketCan, ReceiveHonoursTheTimeout) {
  OPEN_OR_SKIP(a);
  ASSERT_TRUE(a->set_filters(nullptr, 0));  // nothing on a shared bus can wake it
  RxFrame rx;
  int64_t t0 = clock_ns(CLOCK_MONOTONIC);
  EXPECT_EQ(a->hrt_receive(&rx, 0), CanRxResult::kTimeout);
  EXPECT_LT(clock_ns(CLOCK_MONOTONIC) - t0, 50 * kMs);
  // 30 ms is whole ticks at HZ 100, 250 and 1000: the clock-free SO_RCVTIMEO wait, which
  // the kernel's timer wheel ends within the last tick (early, never late).
  t0 = clock_ns(CLOCK_MONOTONIC);
  EXPECT_EQ(a->hrt_receive(&rx, 30 * kMs), CanRxResult::kTimeout);
  const int64_t waited = clock_ns(CLOCK_MONOTONIC) - t0;
  EXPECT_GE(waited, 30 * kMs - a->tick_ns());
  EXPECT_LT(waited, 1000 * kMs);
}

// A wait of whole ticks and a sub-tick rest (SO_RCVTIMEO, then ppoll) ends at the
// deadline, not at the next tick: never early, and not a whole tick late.
TEST_F(SocketCan, ReceiveWaitsTheSubTickRestToo) {
  OPEN_OR_SKIP(a);
  ASSERT_TRUE(a->set_filters(nullptr, 0));
  ASSERT_GT(a->tick_ns(), 0);
  ASSERT_LE(a->tick_ns(), 100 * kMs);
  const int64_t timeout = 2 * a->tick_ns() + a->tick_ns() / 3;
  RxFrame rx;
  const int64_t t0 = clock_ns(CLOCK_MONOTONIC);
  EXPECT_EQ(a->hrt_receive(&rx, timeout), CanRxResult::kTimeout);
  const int64_t waited = clock_ns(CLOCK_MONOTONIC) - t0;
  EXPECT_GE(waited, timeout);
  EXPECT_LT(waited, timeout + 1000 * kMs);  // loose: UML stalls
}

// Frames queued together come in one call, in order, each with its kernel stamp and
// counted; max bounds the batch, and what is left comes with the next call.
TEST_F(SocketCan, ReceiveBurstTakesWhatIsQueued) {
  OPEN_OR_SKIP(a);
  OPEN_OR_SKIP(b);
  const CanFilter only{0x520, 0x7F0, false};
  ASSERT_TRUE(b->set_filters(&only, 1));
  for (uint32_t i = 0; i < 5; ++i) ASSERT_EQ(a->hrt_send(frame(0x520 + i)), CanTxResult::kOk);
  RxFrame rx[4];
  size_t n = 0;
  // The first frame is waited for; by then the kernel may not have queued all five.
  std::vector<uint32_t> ids;
  while (ids.size() < 5) {
    ASSERT_EQ(b->hrt_receive_burst(rx, 4, &n, kWait), CanRxResult::kFrame);
    ASSERT_GE(n, 1u);
    ASSERT_LE(n, 4u);
    for (size_t i = 0; i < n; ++i) {
      EXPECT_GT(rx[i].timestamp_ns, 0);
      ids.push_back(rx[i].frame.id);
    }
  }
  EXPECT_EQ(ids, (std::vector<uint32_t>{0x520, 0x521, 0x522, 0x523, 0x524}));
  EXPECT_EQ(b->counters().rx_frames, 5u);
  EXPECT_EQ(b->hrt_receive_burst(rx, 4, &n, 0), CanRxResult::kTimeout);
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(b->hrt_receive_burst(rx, 0, &n, 0), CanRxResult::kError);
}

TEST_F(SocketCan, ErrorFramesSetTheBusState) {
  // vcan has no controller, so a simulator-style sender injects the driver's reports.
  SocketCanOptions injector;
  injector.allow_error_frame_tx = true;
  SocketCanOptions deaf;
  deaf.error_mask = 0;
  OPEN_WITH_OR_SKIP(sim, injector);
  OPEN_OR_SKIP(joint);
  OPEN_WITH_OR_SKIP(no_errors, deaf);
  OPEN_OR_SKIP(plain);
  ASSERT_TRUE(joint->set_filters(nullptr, 0));  // error frames bypass data filters
  EXPECT_EQ(
      plain->hrt_send(make_state_error_frame(CanBusState::kErrorActive, CanBusState::kBusOff)),
      CanTxResult::kError);  // not allowed by default
  ASSERT_EQ(
      sim->hrt_send(make_state_error_frame(CanBusState::kErrorActive, CanBusState::kErrorPassive)),
      CanTxResult::kOk);
  ASSERT_EQ(sim->hrt_send(make_state_error_frame(CanBusState::kErrorPassive, CanBusState::kBusOff)),
            CanTxResult::kOk);
  RxFrame rx;
  ASSERT_EQ(joint->hrt_receive(&rx, kWait), CanRxResult::kFrame);
  EXPECT_TRUE(rx.frame.flags & CanFrame::kFlagError);
  EXPECT_EQ(rx.frame.id, kCanErrCrtl);
  EXPECT_EQ(joint->hrt_bus_state(), CanBusState::kErrorPassive);
  ASSERT_EQ(joint->hrt_receive(&rx, kWait), CanRxResult::kFrame);
  EXPECT_EQ(rx.frame.id, kCanErrBusOff);
  EXPECT_EQ(joint->hrt_bus_state(), CanBusState::kBusOff);
  ASSERT_EQ(sim->hrt_send(make_state_error_frame(CanBusState::kBusOff, CanBusState::kErrorActive)),
            CanTxResult::kOk);
  ASSERT_EQ(joint->hrt_receive(&rx, kWait), CanRxResult::kFrame);
  EXPECT_EQ(joint->hrt_bus_state(), CanBusState::kErrorActive);
  const CanCounters c = joint->counters();
  EXPECT_EQ(c.error_frames, 3u);
  EXPECT_EQ(c.bus_off, 1u);
  EXPECT_EQ(c.rx_frames, 0u);
  EXPECT_EQ(no_errors->hrt_receive(&rx, 50 * kMs) == CanRxResult::kFrame &&
                (rx.frame.flags & CanFrame::kFlagError),
            false);
}

TEST_F(SocketCan, KernelDropsAreCountedAsOverflow) {
  SocketCanOptions small;
  small.rcvbuf_bytes = 1;  // the kernel rounds up to its minimum (a few frames)
  OPEN_OR_SKIP(a);
  OPEN_WITH_OR_SKIP(b, small);
  const CanFilter only = {0x5AA, 0x7FF, false};
  ASSERT_TRUE(b->set_filters(&only, 1));
  int sent = 0;
  for (int i = 0; i < 2000 && sent < 500; ++i) {
    if (a->hrt_send(frame(0x5AA, 8)) == CanTxResult::kOk) ++sent;
  }
  ASSERT_EQ(sent, 500);
  int got = 0;
  RxFrame rx;
  while (b->hrt_receive(&rx, 100 * kMs) == CanRxResult::kFrame) ++got;
  EXPECT_LT(got, sent);
  // SO_RXQ_OVFL rides on frames queued after a drop (the frames above were all queued
  // before it), so one more frame brings the count; then received + dropped = sent.
  ASSERT_EQ(a->hrt_send(frame(0x5AA, 8)), CanTxResult::kOk);
  ASSERT_EQ(b->hrt_receive(&rx, kWait), CanRxResult::kFrame);
  EXPECT_EQ(b->counters().rx_overflow + static_cast<uint64_t>(got), static_cast<uint64_t>(sent))
      << "received " << got;
}

// Tests that reconfigure an interface use their own vcan (root only, e.g. inside UML), so
// they never disturb vcan0 that other processes share.
class PrivateVcan : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "needs root to create a vcan interface";
    name_ = "mrmt" + std::to_string(getpid() % 100000);
    if (!sh("ip link add dev " + name_ + " type vcan && ip link set up " + name_)) {
      name_.clear();
      GTEST_SKIP() << "cannot create a vcan interface (no vcan module?)";
    }
  }
  void TearDown() override {
    if (!name_.empty()) sh("ip link del " + name_);
  }
  static bool sh(const std::string& cmd) {
    return std::system((cmd + " >/dev/null 2>&1").c_str()) == 0;
  }
  std::unique_ptr<SocketCanPort> open(const SocketCanOptions& options = {}) {
    std::string error;
    auto port = SocketCanPort::open(name_.c_str(), options, &error);
    EXPECT_NE(port, nullptr) << error;
    return port;
  }
  std::string name_;
};

TEST_F(PrivateVcan, OpenExplainsADownInterface) {
  ASSERT_TRUE(sh("ip link set down " + name_));
  std::string error;
  EXPECT_EQ(SocketCanPort::open(name_.c_str(), {}, &error), nullptr);
  EXPECT_NE(error.find("is down"), std::string::npos) << error;
}

TEST_F(PrivateVcan, InterfaceGoingDownIsAnError) {
  auto a = open();
  auto b = open();
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(sh("ip link set down " + name_));
  EXPECT_EQ(a->hrt_send(frame(0x1)), CanTxResult::kError);
  EXPECT_EQ(a->counters().tx_errors, 1u);
  RxFrame rx;
  EXPECT_EQ(b->hrt_receive(&rx, 100 * kMs), CanRxResult::kError);  // ENETDOWN, reported once
}

TEST_F(PrivateVcan, FullTxQueueIsQueueFullAndNeverBlocks) {
  // vcan has no queue. A token-bucket qdisc that lets almost nothing through gives one:
  // once it holds `limit` bytes the kernel refuses frames with ENOBUFS (or EAGAIN when the
  // socket's send buffer, charged for the held frames, fills first).
  const std::string add = "tc qdisc add dev " + name_ + " root tbf rate 8bit burst 100 limit 256";
  if (!sh(add)) {
    sh("modprobe sch_tbf || insmod /usr/lib/uml/modules/$(uname -r)/kernel/net/sched/sch_tbf.ko");
    if (!sh(add)) GTEST_SKIP() << "no tc or no sch_tbf: cannot give vcan a tx queue here";
  }
  SocketCanOptions tiny;
  tiny.sndbuf_bytes = 1;  // kernel minimum
  auto a = open(tiny);
  ASSERT_TRUE(a);
  int ok = 0, full = 0, error = 0;
  const int64_t t0 = clock_ns(CLOCK_MONOTONIC);
  for (int i = 0; i < 200; ++i) {
    switch (a->hrt_send(frame(0x600, 8))) {
      case CanTxResult::kOk:
        ++ok;
        break;
      case CanTxResult::kQueueFull:
        ++full;
        break;
      case CanTxResult::kError:
        ++error;
        break;
    }
  }
  const int64_t took = clock_ns(CLOCK_MONOTONIC) - t0;
  EXPECT_GT(full, 0) << ok << " ok, " << error << " errors";
  EXPECT_EQ(error, 0);
  EXPECT_EQ(a->counters().tx_queue_full, static_cast<uint64_t>(full));
  EXPECT_EQ(a->counters().tx_frames, static_cast<uint64_t>(ok));
  EXPECT_LT(took, 1000 * kMs) << "send() waited for the queue";
}

}  // namespace
}  // namespace mrm
