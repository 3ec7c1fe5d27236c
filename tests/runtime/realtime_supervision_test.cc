// SPDX-License-Identifier: Apache-2.0
// The real-time loop's sensor supervision counts periods of the joint's own
// clock: the fault latches in the N-th period after the last fresh sample,
// whatever the SYNC pattern in between. Deterministic: a scripted clock (each
// period's wake-up is one call, the script sends that period's frames) and the
// in-process bus, one thread.
//
// The regression it catches (seen in faults.vcan.sim_stop_realtime): counting
// cycle runs instead of periods left a period uncounted whenever a SYNC's
// cycle stayed open into the next period, so a SYNC every other period
// without its sample faulted after ~2N periods, not N.
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <vector>

#include "bench_config/bench_loader.h"
#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "runtime/realtime_loop.h"
#include "sim_bus/lockstep_runner.h"
#include "tests/support/inproc_bus.h"
#include "tests/support/shipped_bench.h"

namespace mrm::runtime {
namespace {

constexpr int64_t kPeriodNs = 1'000'000;
constexpr uint32_t kN = 30;         // safety.sensor_fault_cycles of this test
constexpr int64_t kLastFresh = 19;  // periods 0..19 bring SYNC + SENSOR

// The joint's clock: time moves only when the loop sleeps. Each wake-up calls
// the script with the period's index, before the loop reads the bus.
class ScriptedClock final : public Clock {
 public:
  std::function<void(int64_t period, ScriptedClock*)> script;
  int64_t hrt_now_ns() noexcept override { return now_; }
  void hrt_sleep_until(int64_t deadline_ns) noexcept override {
    if (deadline_ns > now_) now_ = deadline_ns;
    if (script) script(now_ / kPeriodNs - 1, this);
  }
  // The period's work takes this long (an overrun when past the next deadline).
  void busy_for(int64_t ns) noexcept { now_ += ns; }

 private:
  int64_t now_ = 0;
};

struct LoopRun {
  std::vector<FaultCode> fault_before;  // the module's fault when period p begins
  std::vector<EmcyMsg> emcys;
  uint64_t missed = 0;
};

// After period kLastFresh: `after(p, sim)` sends period p's frames.
LoopRun RunLoop(const std::function<void(int64_t, CanPort*, ScriptedClock*)>& after,
                uint64_t periods) {
  sim::BenchConfig bench;
  EXPECT_TRUE(test::LoadShippedBench(&bench));
  module::JointModuleConfig cfg = test::ShippedJoint1(bench);
  cfg.safety.sensor_fault_cycles = kN;
  InprocBus bus;
  auto jp = bus.attach({1024, true});
  auto sp = bus.attach({4096, false});
  ScriptedClock clock;
  RealtimeLoopOptions opt;
  opt.period_ns = kPeriodNs;
  opt.sync_timeout_ns = 10'000'000'000;  // the SYNC timeout is not what is tested
  opt.max_cycles = periods;
  RealtimeLoop loop(jp.get(), &clock, opt, nullptr);
  module::JointModule m(cfg, loop.module_port());
  m.boot();
  LoopRun run;
  AliveCounter alive;
  clock.script = [&](int64_t p, ScriptedClock* c) {
    run.fault_before.resize(static_cast<size_t>(p) + 1, FaultCode::kNone);
    run.fault_before[static_cast<size_t>(p)] = m.fault();
    CanFrame f;
    if (p <= kLastFresh) {
      encode_sync(SyncMsg{static_cast<uint32_t>(p)}, &f);
      sp->hrt_send(f);
      SensorMsg s;
      s.cycle = cycle_byte(static_cast<uint32_t>(p));
      s.alive = alive.next();
      s.position_rad = 1e-4 * static_cast<double>(p);  // not frozen
      encode_sensor(1, s, &f);
      sp->hrt_send(f);
      if (p == 0) {
        encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &f);
        sp->hrt_send(f);
      }
    } else {
      after(p, sp.get(), c);
    }
  };
  const std::atomic<bool> stop{false};  // the loop ends after `periods`
  loop.hrt_run(&m, &stop);
  run.missed = loop.stats().missed_cycles;
  RxFrame rx;
  while (sp->hrt_receive(&rx, 0) == CanRxResult::kFrame) {
    EmcyMsg e;
    if (rx.frame.id == emcy_id(1) && decode_emcy(rx.frame, 1, &e) == DecodeResult::kOk)
      run.emcys.push_back(e);
  }
  return run;
}

// The first period in which the module's fault was latched (-1: none).
int64_t FaultPeriod(const LoopRun& r) {
  for (size_t p = 1; p < r.fault_before.size(); ++p)
    if (r.fault_before[p] != FaultCode::kNone) return static_cast<int64_t>(p) - 1;
  return -1;
}

void ExpectSensorTimeoutAfterNPeriods(const LoopRun& r) {
  EXPECT_EQ(FaultPeriod(r), kLastFresh + kN)
      << "the fault must latch in the N-th period (N = " << kN
      << ") after the last fresh sample (period " << kLastFresh << ")";
  ASSERT_FALSE(r.emcys.empty());
  EXPECT_EQ(r.emcys.front().fault, FaultCode::kSensorTimeout);
  EXPECT_EQ(r.emcys.front().detail, kN);
}

// A SYNC every other period, its sample never coming: each SYNC's cycle stays
// open into the next period.
TEST(RealtimeSupervision, SyncEveryOtherPeriodWithoutSamples) {
  const LoopRun r = RunLoop(
      [](int64_t p, CanPort* sim, ScriptedClock*) {
        if (p % 2 != 0) return;
        CanFrame f;
        encode_sync(SyncMsg{static_cast<uint32_t>(p)}, &f);
        sim->hrt_send(f);
      },
      kLastFresh + 3 * kN);
  ExpectSensorTimeoutAfterNPeriods(r);
}

// A SYNC every period, no sample: a held cycle each period.
TEST(RealtimeSupervision, SyncEveryPeriodWithoutSamples) {
  const LoopRun r = RunLoop(
      [](int64_t p, CanPort* sim, ScriptedClock*) {
        CanFrame f;
        encode_sync(SyncMsg{static_cast<uint32_t>(p)}, &f);
        sim->hrt_send(f);
      },
      kLastFresh + 3 * kN);
  ExpectSensorTimeoutAfterNPeriods(r);
}

// The master is gone: local ticks on the joint's clock.
TEST(RealtimeSupervision, SilenceRunsLocalTicks) {
  const LoopRun r = RunLoop([](int64_t, CanPort*, ScriptedClock*) {}, kLastFresh + 3 * kN);
  ExpectSensorTimeoutAfterNPeriods(r);
}

// Silence, and the loop overruns once by 3.2 periods: the 3 periods it skips
// count too (the fault's period stays where it was).
TEST(RealtimeSupervision, SkippedPeriodsCountToo) {
  const LoopRun r = RunLoop(
      [](int64_t p, CanPort*, ScriptedClock* c) {
        if (p == kLastFresh + 6) c->busy_for(kPeriodNs * 16 / 5);
      },
      kLastFresh + 3 * kN);
  EXPECT_EQ(r.missed, 3u);
  ExpectSensorTimeoutAfterNPeriods(r);
}

// A sample in the middle of the silence ends the streak: the fault comes N
// periods after it.
TEST(RealtimeSupervision, AFreshSampleRestartsTheCount) {
  AliveCounter alive;
  const int64_t again = kLastFresh + kN - 2;  // one period before the old fault
  const LoopRun r = RunLoop(
      [&](int64_t p, CanPort* sim, ScriptedClock*) {
        if (p != again) return;
        CanFrame f;
        encode_sync(SyncMsg{static_cast<uint32_t>(p)}, &f);
        sim->hrt_send(f);
        SensorMsg s;
        s.cycle = cycle_byte(static_cast<uint32_t>(p));
        for (int i = 0; i <= kLastFresh + 1; ++i) s.alive = alive.next();
        s.position_rad = 5e-3;
        encode_sensor(1, s, &f);
        sim->hrt_send(f);
      },
      again + 2 * kN);
  EXPECT_EQ(FaultPeriod(r), again + kN);
}

}  // namespace
}  // namespace mrm::runtime
