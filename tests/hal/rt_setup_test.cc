// SPDX-License-Identifier: Apache-2.0
// rt_setup() either succeeds or explains itself; which one depends on the privileges the
// test runs with (root in UML: success; an unprivileged CI container: the EPERM advice).
#include "hal/rt_setup.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <string>

namespace mrm {
namespace {

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

TEST(RtSetup, PrefaultsAStackThatFits) {
  const RtResult r = prefault_stack(64);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.message.empty());
  EXPECT_TRUE(prefault_stack(0).ok);
}

TEST(RtSetup, RefusesToPrefaultMoreStackThanThereIs) {
  const RtResult r = prefault_stack(size_t{1} << 30);  // 1 TiB
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.message, "KiB of stack left")) << r.message;
}

TEST(RtSetup, PinsToAnAllowedCpuAndExplainsABadOne) {
  cpu_set_t old;
  ASSERT_EQ(sched_getaffinity(0, sizeof(old), &old), 0);
  int cpu = 0;
  while (!CPU_ISSET(cpu, &old)) ++cpu;
  const RtResult r = pin_to_cpu(cpu);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(sched_getcpu(), cpu);

  const RtResult bad = pin_to_cpu(-1);
  EXPECT_FALSE(bad.ok);
  EXPECT_TRUE(contains(bad.message, "out of range")) << bad.message;
  const RtResult offline = pin_to_cpu(CPU_SETSIZE - 1);
  EXPECT_FALSE(offline.ok);
  EXPECT_TRUE(contains(offline.message, "errno")) << offline.message;
  ASSERT_EQ(sched_setaffinity(0, sizeof(old), &old), 0);
}

TEST(RtSetup, FifoPrioritySucceedsOrNamesTheLimitToRaise) {
  EXPECT_TRUE(contains(set_fifo_priority(1000).message, "out of range"));
  const RtResult r = set_fifo_priority(10);
  if (r.ok) {
    int policy = 0;
    sched_param param{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(param.sched_priority, 10);
    param.sched_priority = 0;
    ASSERT_EQ(pthread_setschedparam(pthread_self(), SCHED_OTHER, &param), 0);
  } else {
    EXPECT_TRUE(contains(r.message, "errno")) << r.message;
    EXPECT_TRUE(contains(r.message, "LimitRTPRIO=")) << r.message;
    EXPECT_TRUE(contains(r.message, "rtprio")) << r.message;
  }
}

TEST(RtSetup, LockMemorySucceedsOrNamesTheLimitToRaise) {
  const RtResult r = lock_memory();
  if (r.ok) {
    munlockall();
  } else {
    EXPECT_TRUE(contains(r.message, "mlockall")) << r.message;
    EXPECT_TRUE(contains(r.message, "LimitMEMLOCK=")) << r.message;
  }
}

TEST(RtSetup, AllStepsRunAndEveryFailureIsListed) {
  RtOptions options;
  options.lock_memory = false;
  options.cpu = -2;                      // never pinned: -1 and below mean "keep"
  options.fifo_priority = 1000;          // out of range
  options.prefault_stack_kib = 1 << 30;  // too big
  const RtResult r = rt_setup(options);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.message, "out of range")) << r.message;
  EXPECT_TRUE(contains(r.message, "stack left")) << r.message;
  EXPECT_TRUE(contains(r.message, "\n")) << r.message;
  EXPECT_TRUE(rt_setup(RtOptions{false, 0, -1, 16}).ok);
}

}  // namespace
}  // namespace mrm
