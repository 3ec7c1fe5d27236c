// SPDX-License-Identifier: Apache-2.0
// mrm-trace busload's planning (trace/busload.h): the FD frame
// times worked out by hand from the bit counts, a bench's buses against its
// load limit, and the minimum a joint-cycle's FD frames are compared with.
#include <gtest/gtest.h>

#include <string>

#include "bench_config/bench_loader.h"
#include "trace/busload.h"

namespace mrm::trace {
namespace {

const BusRates k1M5M{1e6, 5e6};

CanFrame fd_frame(uint8_t len) {
  CanFrame f;
  f.len = len;
  f.flags = CanFrame::kFlagFd | CanFrame::kFlagBrs;
  return f;
}

// Arbitration 17 bits + 4 stuff + tail 13 = 34 nominal bits; the data phase
// is ESI + DLC + 8n, stuffed one in four, + 27 (stuff count, CRC-17, fixed stuff).
TEST(BusloadFd, FrameBitsByHand) {
  EXPECT_DOUBLE_EQ(worst_case_bits(fd_frame(8)).nominal_bits, 34.0);
  EXPECT_DOUBLE_EQ(worst_case_bits(fd_frame(8)).data_bits, 69.0 + 17.0 + 27.0);  // SENSOR
  EXPECT_DOUBLE_EQ(worst_case_bits(fd_frame(5)).data_bits, 45.0 + 11.0 + 27.0);  // COMMAND
  EXPECT_DOUBLE_EQ(worst_case_bits(fd_frame(4)).data_bits, 37.0 + 9.0 + 27.0);   // SYNC
  EXPECT_NEAR(worst_case_bits(fd_frame(8)).seconds(k1M5M), 56.6e-6, 1e-12);
}

TEST(BusloadFd, JointCycleAgainstTheMinimumForItsData) {
  const JointCycleFd j = joint_cycle_fd(k1M5M);
  EXPECT_EQ(j.sensor_bits, 63);   // 24 + 16 + 8 + 4 + 3 flags + 8 CRC
  EXPECT_EQ(j.command_bits, 37);  // 16 + 8 + 4 + 1 + 8 CRC
  EXPECT_NEAR(j.layout_s, 56.6e-6 + 50.6e-6, 1e-12);
  // Unpadded: 63 bits -> dyn 68, stuff 17; 37 -> dyn 42, stuff 10.
  EXPECT_NEAR(j.two_frames_s, 68e-6 + (68 + 17 + 27 + 42 + 10 + 27) / 5e6, 1e-12);
  EXPECT_NEAR(j.bits_only_s, 100 / 5e6, 1e-15);
  EXPECT_GE(j.layout_s, j.two_frames_s);
  EXPECT_LT(j.layout_s / j.two_frames_s, 1.01);
}

sim::BenchConfig arm(int joints, wire::BusFormat format, std::vector<sim::BusSegment> buses) {
  sim::BenchConfig b;
  b.plant.n = joints;
  b.period_s = 1e-3;
  b.safety.status_every_cycles = 100;
  b.bus.format = format;
  b.bus.buses = std::move(buses);
  return b;
}

TEST(BusloadPlan, TheShippedSixJointChainFitsOneFdBusAndNotAClassicOne) {
  sim::BenchConfig b;
  std::string error;
  ASSERT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/chain_6joint.yaml", &b, &error)) << error;
  const BenchBusPlan p = plan_bench_bus(b);
  EXPECT_EQ(p.format, wire::BusFormat::kFd);
  ASSERT_EQ(p.buses.size(), 1u);
  EXPECT_EQ(p.buses[0].joints, 6);
  EXPECT_TRUE(p.fits);
  EXPECT_LE(p.buses[0].fd.load, 0.7);
  EXPECT_GT(p.buses[0].classic.load, 1.0);
  EXPECT_EQ(p.max_classic, 2);
  EXPECT_EQ(p.max_fd, 6);
}

// Authenticated (bus.authenticate), SENSOR and COMMAND grow to 12 bytes and
// SYNC to 12: at 1 / 5 Mbit/s the six joints no longer fit one bus within
// 70 % (four do); at an 8 Mbit/s data phase they fit again.
TEST(BusloadPlan, TheAuthenticatedSixJointChainNeedsAFasterDataPhase) {
  sim::BenchConfig b;
  std::string error;
  ASSERT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/chain_6joint.yaml", &b, &error)) << error;
  const double plain = plan_bench_bus(b).buses[0].fd.load;
  b.bus.authenticate = true;
  BenchBusPlan p = plan_bench_bus(b);
  EXPECT_TRUE(p.authenticated);
  EXPECT_GT(p.buses[0].fd.load, 1.2 * plain);
  EXPECT_FALSE(p.fits);
  EXPECT_EQ(p.max_fd, 4);
  b.bus.data_bitrate_bps = 8e6;
  p = plan_bench_bus(b);
  EXPECT_TRUE(p.fits);
  EXPECT_EQ(p.max_fd, 6);
}

TEST(BusloadPlan, TwelveJointsNeedTwoFdBuses) {
  std::vector<int> all, first, second;
  for (int j = 1; j <= 12; ++j) (j <= 6 ? first : second).push_back(j), all.push_back(j);
  const BenchBusPlan one = plan_bench_bus(arm(12, wire::BusFormat::kFd, {{"can0", all}}));
  EXPECT_FALSE(one.fits);
  EXPECT_GT(one.buses[0].fd.load, 1.0);
  const BenchBusPlan two =
      plan_bench_bus(arm(12, wire::BusFormat::kFd, {{"can0", first}, {"can1", second}}));
  ASSERT_EQ(two.buses.size(), 2u);
  EXPECT_TRUE(two.fits);
  EXPECT_EQ(two.buses[1].interface, "can1");
  EXPECT_DOUBLE_EQ(two.buses[0].fd.load, two.buses[1].fd.load);
  // The same split as classic frames: far above the limit on each bus.
  const BenchBusPlan classic =
      plan_bench_bus(arm(12, wire::BusFormat::kClassic, {{"can0", first}, {"can1", second}}));
  EXPECT_FALSE(classic.fits);
  EXPECT_FALSE(classic.buses[0].fits);
}

TEST(BusloadPlan, TheLimitAndTheBitRatesComeFromTheBench) {
  sim::BenchConfig b = arm(3, wire::BusFormat::kClassic, {});
  b.bus.load_limit = 0.9;
  EXPECT_TRUE(plan_bench_bus(b).fits);  // 3 joints: 82 % + status
  EXPECT_EQ(plan_bench_bus(b).max_classic, 3);
  b.bus.load_limit = 0.7;
  EXPECT_FALSE(plan_bench_bus(b).fits);
  b.bus.bitrate_bps = 5e5;  // half the rate: not even one joint pair
  EXPECT_EQ(plan_bench_bus(b).max_classic, 1);
}

}  // namespace
}  // namespace mrm::trace
