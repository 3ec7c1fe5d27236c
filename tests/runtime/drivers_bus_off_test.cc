// SPDX-License-Identifier: Apache-2.0
// The bus-off a CAN port reports reaches the joint module through both of
// mrm-joint's drivers (lock-step and real-time), on tests/support/inproc_bus (vcan has
// no bus-off): fault bus_off while bus-off, EMCY 0x8140 "bus off recovered"
// once the controller is error-active again.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "bench_config/bench_loader.h"
#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "hal/monotonic_clock.h"
#include "runtime/lockstep_driver.h"
#include "runtime/realtime_loop.h"
#include "sim_bus/lockstep_runner.h"
#include "tests/support/inproc_bus.h"

namespace mrm::runtime {
namespace {

module::JointModuleConfig Joint1(sim::BenchConfig* bench) {
  std::string error;
  EXPECT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", bench, &error))
      << error;
  return sim::joint_module_config(*bench, bench->situations.at("delighting"), 0,
                                  control::ControllerKind::kAdrc);
}

// The stimulus's own timing, not a synchronisation: the loop under test runs
// on its real-time clock, and the script spaces its cycles and holds the
// bus-off for that long in the same time.
void Pause(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

// The bench master and sensor board: a few cycles, NMT start, then bus-off
// of the joint's controller for a while, then error-active again.
void Script(InprocBus* bus, CanPort* sim, const CanPort* joint_port) {
  AliveCounter alive;
  for (uint32_t k = 0; k < 5; ++k) {
    CanFrame f;
    encode_sync(SyncMsg{k}, &f);
    sim->hrt_send(f);
    SensorMsg s;
    s.cycle = cycle_byte(k);
    s.alive = alive.next();
    encode_sensor(1, s, &f);
    sim->hrt_send(f);
    if (k == 0) {
      encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &f);
      sim->hrt_send(f);
    }
    Pause(20);
  }
  bus->set_bus_state(joint_port, CanBusState::kBusOff);
  Pause(300);
  bus->set_bus_state(joint_port, CanBusState::kErrorActive);
  Pause(300);
}

int BusOffRecoveredEmcys(CanPort* sim) {
  int n = 0;
  RxFrame rx;
  while (sim->hrt_receive(&rx, 0) == CanRxResult::kFrame) {
    EmcyMsg e;
    if (rx.frame.id == emcy_id(1) && decode_emcy(rx.frame, 1, &e) == DecodeResult::kOk &&
        e.error_code == static_cast<uint16_t>(EmcyCode::kBusOffRecovered))
      ++n;
  }
  return n;
}

TEST(DriverBusOff, LockstepDriverLatchesBusOff) {
  sim::BenchConfig bench;
  const module::JointModuleConfig cfg = Joint1(&bench);
  InprocBus bus;
  auto jp = bus.attach({1024, true});
  auto sp = bus.attach({1024, false});
  module::JointModule m(cfg, jp.get());
  m.boot();
  MonotonicClock clock;
  std::atomic<bool> stop{false};
  std::thread driver([&] { hrt_run_lockstep(&m, jp.get(), &clock, bench.safety, nullptr, &stop); });
  Script(&bus, sp.get(), jp.get());
  stop = true;
  driver.join();
  EXPECT_EQ(m.fault(), FaultCode::kBusOff);
  EXPECT_EQ(m.counters().bus_off, 1u);
  EXPECT_EQ(BusOffRecoveredEmcys(sp.get()), 1);  // the one sent after recovery
}

TEST(DriverBusOff, RealtimeLoopLatchesBusOff) {
  sim::BenchConfig bench;
  module::JointModuleConfig cfg = Joint1(&bench);
  cfg.safety.sensor_fault_cycles = 1'000'000;  // the script's pauses are no sensor fault
  InprocBus bus;
  auto jp = bus.attach({1024, true});
  auto sp = bus.attach({1024, false});
  MonotonicClock clock;
  RealtimeLoopOptions opt;
  opt.sync_timeout_ns = 10'000'000'000;
  RealtimeLoop loop(jp.get(), &clock, opt, nullptr);
  module::JointModule m(cfg, loop.module_port());
  m.boot();
  std::atomic<bool> stop{false};
  std::thread driver([&] { loop.hrt_run(&m, &stop); });
  Script(&bus, sp.get(), jp.get());
  stop = true;
  driver.join();
  EXPECT_EQ(m.fault(), FaultCode::kBusOff);
  EXPECT_EQ(m.counters().bus_off, 1u);
  EXPECT_EQ(BusOffRecoveredEmcys(sp.get()), 1);
}

}  // namespace
}  // namespace mrm::runtime
