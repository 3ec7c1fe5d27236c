// SPDX-License-Identifier: Apache-2.0
// The monitor's and the yielding policy's real-time calls are noexcept and
// never touch the heap nor a lock. This binary links the allocation
// interposer (tests/support/alloc_interposer.h) and counts around them,
// through quiet cycles, contacts of every class and the yield's whole cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "firmware/interaction/contact_monitor.h"
#include "firmware/interaction/yield_policy.h"
#include "tests/support/alloc_interposer.h"

namespace mrm::interaction {
namespace {

ContactMonitor monitor;
YieldPolicy policy;
const ContactInput kInput{};
const ContactReport kReport{};
static_assert(noexcept(monitor.hrt_step(kInput, 0u)) && noexcept(monitor.reset()));
static_assert(noexcept(policy.hrt_step(kReport, 0.0, 0.0, 0.0)) && noexcept(policy.reset()));
// Plain data, fixed size: can live in static storage on an MCU.
static_assert(std::is_trivially_copyable_v<ContactReport>);
static_assert(std::is_trivially_destructible_v<ContactMonitor> &&
              std::is_trivially_destructible_v<YieldPolicy>);

TEST(AllocationFree, InterposerCountsADeliberateNew) {
  EXPECT_EQ(test::CountADeliberateNew().new_delete, 2);  // new + delete
}

TEST(AllocationFree, MonitorAndYieldThroughEveryClass) {
  const control::JointControlParams cp;
  InteractionParams ip;
  ip.yield_enable = 1.0;
  monitor.configure(ip, cp);
  policy.configure(ip, cp);
  uint32_t episodes = 0;
  int yielded = 0;
  test::AllocCounts n;
  {
    test::AllocScope armed;
    for (uint32_t k = 0; k < 40000; ++k) {
      const double t = k * cp.period_s;
      ContactInput in;
      // A tap at 5 s, a handshake at 10-14 s, a beating at 20-25 s (mode B).
      const double tap = (t > 5.0 && t < 5.03) ? 2.0 : 0.0;
      const double shake = (t > 10.0 && t < 14.0) ? 0.6 * std::sin(8.0 * t) : 0.0;
      const double beat = (t > 20.0 && t < 25.0 && std::fmod(t, 0.4) < 0.03) ? 0.2 : 0.0;
      in.tau_sensor_nm = std::cos(0.2 * t) - tap - shake;
      in.x3 = -cp.gear_ratio * beat / (cp.rotor_inertia_kgm2 * cp.gear_ratio * cp.gear_ratio);
      const ContactReport& r = monitor.hrt_step(in, k);
      policy.hrt_step(r, 0.1, 0.0, 0.0);
      episodes = r.episodes;
      yielded += policy.state() != YieldState::kFollowing;
    }
    armed.Disarm();
    n = armed.counts();
  }
  EXPECT_EQ(episodes, 3u) << "the tap, the handshake and the beating";
  EXPECT_GT(yielded, 0);
  EXPECT_EQ(n.new_delete, 0);
  EXPECT_EQ(n.c_alloc, 0);
  EXPECT_EQ(n.mutex, 0);
}

}  // namespace
}  // namespace mrm::interaction
