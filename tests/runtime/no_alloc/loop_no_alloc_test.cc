// SPDX-License-Identifier: Apache-2.0
// Proves that mrm-joint's real-time loop (runtime/realtime_loop.h),
// RUNNING — thousands of 1 ms cycles with CAN traffic both ways, NMT, held
// and invalid samples, a sensor-timeout fault with its EMCY, a reset and a
// restart, telemetry on, statistics snapshots taken from another thread —
// allocates nothing, takes no mutex and writes nothing from its thread.
//
// How: this binary links the allocation interposer
// (tests/support/alloc_interposer.h): the C allocator (malloc, free, calloc,
// realloc, aligned_alloc, posix_memalign, memalign), every replaceable
// operator new/delete, and pthread_mutex_lock/trylock. Calls are counted per
// thread: an AllocScope arms the loop thread only, around the whole of
// RealtimeLoop::run(). Writes are checked with the kernel's own per-thread
// count of write system calls (/proc/thread-self/io, syscw), before and after.
// The CAN link is runtime/spsc_can_link.h (lock-free rings), not
// tests/support/inproc_bus (which locks a mutex by design); the clock is the real
// MonotonicClock (clock_gettime / clock_nanosleep).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <new>
#include <string>
#include <thread>

#include "bench_config/bench_loader.h"
#include "firmware/module/joint_module.h"
#include "hal/monotonic_clock.h"
#include "runtime/realtime_loop.h"
#include "runtime/spsc_can_link.h"
#include "sim_bus/lockstep_runner.h"
#include "sim_bus/sim_endpoint.h"
#ifndef MRM_WITHOUT_INTERPOSER
#include "tests/support/alloc_interposer.h"
#endif
#include "tests/support/shipped_bench.h"
#include "tests/support/temp_path.h"
#include "tests/support/thread_io.h"

namespace mrm::runtime {
namespace {

struct Counts {
  long c = 0, news = 0, mutexes = 0;
  long long syscw = -1;  // write system calls of the thread during the region
};

#ifdef MRM_WITHOUT_INTERPOSER
// The tsan preset's build (rt_tsan.*): ThreadSanitizer owns malloc, so the
// interposer is out; the same loop and threads run, their races are TSan's
// to find, and the allocation proof is the ordinary build's.
constexpr bool kCounted = false;
template <typename Fn>
Counts RunArmed(Fn fn) {
  std::thread t(fn);
  t.join();
  return {};
}
#else
constexpr bool kCounted = true;
// Runs fn on a new thread with the counters armed on that thread only.
template <typename Fn>
Counts RunArmed(Fn fn) {
  Counts out;
  std::thread t([&] {
    const long long w0 = test::ThreadSyscw();
    {
      test::AllocScope armed;
      fn();
      armed.Disarm();
      const test::AllocCounts n = armed.counts();
      out.c = n.c_alloc;
      out.news = n.new_delete;
      out.mutexes = n.mutex;
    }
    const long long w1 = test::ThreadSyscw();
    out.syscw = (w0 < 0 || w1 < 0) ? -1 : w1 - w0;
  });
  t.join();
  return out;
}
#endif

#ifndef MRM_WITHOUT_INTERPOSER
TEST(LoopNoAllocInterposer, CountsOnTheArmedThreadOnly) {
  std::atomic<bool> go{false};
  std::thread other([&] {
    while (!go.load()) std::this_thread::yield();
    for (int i = 0; i < 100; ++i) delete new int(i);  // not armed: not counted
  });
  std::mutex mu;
  const Counts c = RunArmed([&] {
    go = true;
    test::g_alloc_sink = new int(1);
    delete static_cast<int*>(test::g_alloc_sink);
    test::g_alloc_sink = std::malloc(8);
    std::free(test::g_alloc_sink);
    mu.lock();
    mu.unlock();
    std::FILE* f = std::fopen("/dev/null", "w");
    std::fputs("x", f);
    std::fflush(f);
    std::fclose(f);
  });
  other.join();
  EXPECT_EQ(c.news, 2);  // new + delete
  EXPECT_GE(c.c, 2);     // malloc + free (+ the FILE)
  EXPECT_EQ(c.mutexes, 1);
  EXPECT_GE(c.syscw, 1);  // the fflush wrote
}
#endif

// The simulator's side of the link: SYNC + SENSOR every millisecond, takes
// the commands; scripted faults. Runs on its own (unarmed) thread.
struct SimScript {
  uint32_t start_at = 5;         // NMT start
  uint32_t crc_from = 1000;      // 2 corrupted samples: held, no fault
  uint32_t silent_from = 1500;   // the master goes silent (no SYNC, no SENSOR)...
  uint32_t silent_until = 2500;  // ...for 1 s: sensor timeout, then SYNC lost
  uint32_t reset_at = 2510;      // NMT reset node (clears the latched fault)
  uint32_t restart_at = 2520;    // NMT start again
};

void RunSim(CanPort* port, Clock* clock, const std::atomic<bool>* stop, const SimScript& s,
            sim::EndpointCounters* out, int* emcy_frames) {
  sim::SimEndpoint ep(1, 5);
  sim::SensorFaultInjection inj;
  inj.joint = 1;
  inj.from_cycle = s.crc_from;
  inj.cycles = 2;
  inj.kind = sim::SensorFaultInjection::kBadCrc;
  ep.set_fault_injection(inj);
  const int64_t period = 1'000'000;
  int64_t next = clock->hrt_now_ns();
  double tau[1] = {};
  auto send_nmt = [&](NmtCommand c) {
    CanFrame f;
    encode_nmt(NmtMsg{c, 1}, &f);
    port->hrt_send(f);
  };
  for (uint32_t k = 0; !stop->load(); ++k) {
    const bool silent = k >= s.silent_from && k < s.silent_until;
    if (!silent) {
      port->hrt_send(ep.hrt_sync_frame(k));
      CanFrame f;
      // A live torque sensor: a count of noise (a constant reading is a frozen one).
      if (ep.hrt_sensor_frame(0, k, 0.02 * std::sin(k * 1e-3), 1e-3 * static_cast<double>(k % 3),
                              &f))
        port->hrt_send(f);
    }
    if (k == s.start_at || k == s.restart_at) send_nmt(NmtCommand::kStart);
    if (k == s.reset_at) send_nmt(NmtCommand::kResetNode);
    next += period;
    clock->hrt_sleep_until(next);  // the bench's pace: one cycle a period
    RxFrame rx;
    while (port->hrt_receive(&rx, 0) == CanRxResult::kFrame) {
      if (classify(rx.frame.id).type == MessageType::kEmcy) ++*emcy_frames;
      ep.hrt_on_frame(rx.frame);
    }
    if (!silent) ep.hrt_close_cycle(tau);
  }
  *out = ep.counters();
}

#ifdef MRM_WITHOUT_INTERPOSER
#define MRM_LOOP_TEST RunningLoopWithTrafficFaultsAndTelemetryUnderTsan
#else
#define MRM_LOOP_TEST RunningLoopWithTrafficFaultsAndTelemetryAllocatesNothing
#endif
TEST(LoopNoAlloc, MRM_LOOP_TEST) {
  sim::BenchConfig bench;
  ASSERT_TRUE(test::LoadShippedBench(&bench));
  module::JointModuleConfig cfg = test::ShippedJoint1(bench);
  std::string error;
  // 300 ms of held (or skipped) periods before the fault: a stall of the
  // loop thread must not add one. Measured: cyclictest's worst wake-up on
  // this 2-core host at load 8.6 was 154 ms (tests/hil/platform_periodic_wakeup.sh),
  // and with N = 50 a 54.9 ms stall after the restart latched kTimingOverrun
  // (1 run in 12 at load 6). The 1 s silence still faults.
  cfg.safety.sensor_fault_cycles = 300;

  MonotonicClock clock;
  auto link = std::make_unique<SpscCanLink>(&clock);
  const std::string log = test::TempPath("mrm_loop_no_alloc", ".csv");
  TelemetryLogger telemetry;
  ASSERT_TRUE(telemetry.start(log, &error)) << error;

  RealtimeLoopOptions opt;
  opt.period_ns = 1'000'000;
  opt.sync_timeout_ns = 600'000'000;  // inside the 1 s silence, 4x the worst stall
  opt.max_cycles = 4000;
  auto loop = std::make_unique<RealtimeLoop>(link->a(), &clock, opt, &telemetry);
  module::JointModule m(cfg, loop->module_port());
  m.boot();

  std::atomic<bool> stop_loop{false}, stop_sim{false};
  sim::EndpointCounters sim_counters;
  int emcy_frames = 0;
  std::thread sim(RunSim, link->b(), &clock, &stop_sim, SimScript{}, &sim_counters, &emcy_frames);
  // Statistics snapshots from another thread while the loop runs (SIGUSR1's path).
  std::atomic<bool> armed_loop_done{false};
  int snapshots = 0;
  std::thread reporter([&] {
    while (!armed_loop_done.load()) {
      loop->request_snapshot();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // a rate: 10 requests a second
      LoopStats s;
      while (loop->take_snapshot(&s)) ++snapshots;
    }
  });

  const Counts c = RunArmed([&] { loop->hrt_run(&m, &stop_loop); });
  armed_loop_done = true;
  reporter.join();
  stop_sim = true;
  sim.join();
  ASSERT_TRUE(telemetry.stop(&error)) << error;

  // The proof.
  if (kCounted) {
    EXPECT_EQ(c.c, 0) << "malloc-family calls from the loop thread";
    EXPECT_EQ(c.news, 0) << "operator new/delete calls from the loop thread";
    EXPECT_EQ(c.mutexes, 0) << "mutex locks from the loop thread";
    EXPECT_EQ(c.syscw, 0) << "write system calls from the loop thread";
  }

  // And that the loop really ran everything the test claims.
  const LoopStats& st = loop->stats();
  print_loop_stats(st, opt.period_ns, "test loop", stdout);
  EXPECT_EQ(st.cycles, 4000u);
  EXPECT_GT(st.frames, 2000u);
  EXPECT_GT(st.local_ticks, 0u);
  EXPECT_EQ(st.sync_timeouts, 1u);
  EXPECT_EQ(st.wake.count, st.cycles);
  EXPECT_GE(snapshots, 5);
  const module::ModuleCounters& mc = m.counters();
  EXPECT_EQ(mc.faults, 1u);   // the silence: sensor timeout (first cause latched)
  EXPECT_GE(mc.bad_crc, 2u);  // the injected CRCs
  EXPECT_GT(mc.held_cycles, 3u);
  EXPECT_EQ(m.fault(), FaultCode::kNone);            // reset node cleared it
  EXPECT_EQ(m.nmt_state(), NmtState::kOperational);  // and started again
  EXPECT_GE(emcy_frames, 2);                         // the fault and the error reset
  // Every COMMAND the loop sent reached the simulator intact. Whether it landed
  // in its own cycle (commands_ok) or a later one (late) depends on how the
  // host schedules the two threads, which is tools/loop-latency's business,
  // not this test's: under load most can be late.
  EXPECT_EQ(sim_counters.rejected, 0u);
  EXPECT_GT(sim_counters.commands_ok + sim_counters.late, 2000u)
      << "ok " << sim_counters.commands_ok << " late " << sim_counters.late;
  EXPECT_GT(telemetry.written(), 2000u);
  EXPECT_EQ(telemetry.dropped(), 0u);
  std::remove(log.c_str());
}

}  // namespace
}  // namespace mrm::runtime
