// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/modules_only.h"

#include <chrono>
#include <cstdio>
#include <thread>

#include "firmware/protocol/codec.h"

namespace mrm::sim {

namespace {
bool hrt_send_retry(CanPort* port, Clock* clock, const CanFrame& f) noexcept {
  for (int i = 0; i < 1000; ++i) {  // a full vcan queue is transient
    const CanTxResult r = port->hrt_send(f);
    if (r == CanTxResult::kOk) return true;
    if (r == CanTxResult::kError) return false;
    clock->hrt_sleep_until(clock->hrt_now_ns() + 50'000);
  }
  return false;
}
}  // namespace

ModulesRun hrt_run_modules_only(CanPort* port, Clock* clock, SimulatedModules* plant,
                                SimEndpoint* endpoint, MetricsAccumulator* metrics, CsvWriter* csv,
                                uint64_t cycles, MasterWait wait, const std::atomic<bool>* stop,
                                std::atomic<uint64_t>* closed) noexcept {
  ModulesRun run;
  const int n = plant->joints();
  bool open = false;
  double tau[kMaxJoints] = {};
  CycleRecord rec;
  auto hrt_close = [&] {
    endpoint->hrt_close_cycle(tau);
    plant->hrt_apply(tau, nullptr, &rec);
    metrics->hrt_add(rec);
    csv->hrt_write(rec);
    open = false;
    ++run.cycles;
    if (closed) closed->store(run.cycles, std::memory_order_relaxed);
  };
  int64_t last_sync = clock->hrt_now_ns();
  bool have_counter = false;
  uint32_t last_counter = 0;
  // The master's last SYNC is counter cycles-1: once that cycle is closed the
  // run is over, also when lost SYNCs left fewer cycles run (counting cycles
  // run waited for SYNCs the master never sends: tools/fault-matrix).
  auto hrt_last_closed = [&] { return have_counter && !open && last_counter + 1 >= cycles; };
  // The master has ended: its frames are all queued (the kernel delivered
  // them to every socket as it took them), so a receive that finds none
  // after the flag was seen ends the run.
  bool ending = false;
  while (run.cycles < cycles && !stop->load() && !hrt_last_closed()) {
    const int64_t left =
        last_sync + (have_counter ? wait.between_ns : wait.first_ns) - clock->hrt_now_ns();
    if (left <= 0) {
      run.master_silent = true;
      break;
    }
    if (!ending && wait.master_ended && wait.master_ended->load()) ending = true;
    RxFrame rx;
    if (port->hrt_receive(&rx, ending ? 0 : std::min<int64_t>(left, 100'000'000)) !=
        CanRxResult::kFrame) {
      if (ending) {
        run.master_ended = true;
        if (open) {
          ++run.closed_at_end;  // the endpoint counts the missing commands
          hrt_close();
        }
        for (uint64_t c = uint64_t{last_counter} + 1; have_counter && c < cycles; ++c) {
          endpoint->hrt_sync_frame(static_cast<uint32_t>(c));
          ++run.lost_at_end;
          ++run.lost_syncs;
          hrt_close();
        }
        break;
      }
      continue;
    }
    const FrameKind k = classify(rx.frame.id);
    SyncMsg sync;
    if (k.type == MessageType::kSync && endpoint->hrt_take_sync(rx.frame, &sync)) {
      last_sync = clock->hrt_now_ns();
      if (have_counter && sync.counter == last_counter) {
        // A duplicated SYNC (netem duplicate, a repeating master): running it
        // stepped the plant twice and sent a second SENSOR frame for the
        // cycle, which the joints refuse as stale.
        ++run.repeated_syncs;
        continue;
      }
      // SYNCs lost on the bus: the plant moved on through those periods (the
      // amplifier holding its torque, its watchdog counting), so they are run
      // without commands and the plant's time stays the master's counter (a
      // plant that stood still put the joints' trajectory ahead of it by a
      // period per lost SYNC: the tracking error tools/fault-matrix showed).
      const uint32_t gap_from = last_counter + 1;
      const bool gap = have_counter && sync.counter > gap_from && sync.counter - gap_from < cycles;
      have_counter = true;
      last_counter = sync.counter;
      ++run.syncs;
      if (open) {
        ++run.closed_on_sync;
        hrt_close();
        if (run.cycles >= cycles || last_counter >= cycles) break;
      }
      for (uint32_t c = gap_from; gap && c != sync.counter && run.cycles < cycles; ++c) {
        endpoint->hrt_sync_frame(c);
        ++run.lost_syncs;
        hrt_close();
      }
      if (run.cycles >= cycles) break;
      endpoint->hrt_sync_frame(sync.counter);  // opens the cycle (the frame is the master's)
      open = true;
      for (int i = 0; i < n; ++i) {
        const SensorReading& s = plant->reading(i);
        CanFrame f;
        if (s.has_motor_encoder) {  // the motor encoder's frame first (wire_table.h, MOTOR)
          endpoint->hrt_motor_frame(i, sync.counter, s.theta_rad, &f);
          if (!hrt_send_retry(port, clock, f)) ++run.tx_fail;
        }
        if (endpoint->hrt_sensor_frame(i, sync.counter, s.encoder_rad, s.tau_sensor_nm, &f) &&
            !hrt_send_retry(port, clock, f))
          ++run.tx_fail;
      }
      continue;
    }
    if (k.type == MessageType::kNmt || k.type == MessageType::kHeartbeat) continue;
    endpoint->hrt_on_frame(rx.frame);
    if (open && endpoint->hrt_all_commands()) hrt_close();
  }
  run.last_counter = last_counter;
  return run;
}

ModulesRun run_modules_only(CanPort* port, Clock* clock, SimulatedModules* plant,
                            SimEndpoint* endpoint, MetricsAccumulator* metrics, CsvWriter* csv,
                            uint64_t cycles, MasterWait wait, const std::atomic<bool>* stop,
                            bool progress) {
  std::atomic<uint64_t> closed{0};
  std::atomic<bool> done{false};
  std::thread shown;
  if (progress) {
    const double period_s = plant->period_s();
    shown = std::thread([&closed, &done, period_s] {
      for (int tick = 1; !done.load(); ++tick) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (tick % 50 == 0) {  // every 5 s, as often as the loop closed 5000 cycles of 1 ms
          const double t = static_cast<double>(closed.load()) * period_s;
          std::fprintf(stderr, "\r  mrm-sim modules %8.1f s", t);
        }
      }
      std::fprintf(stderr, "\r%60s\r", "");
    });
  }
  const ModulesRun run =
      hrt_run_modules_only(port, clock, plant, endpoint, metrics, csv, cycles, wait, stop, &closed);
  done.store(true);
  if (shown.joinable()) shown.join();
  return run;
}

}  // namespace mrm::sim
