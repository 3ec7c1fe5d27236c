#include "sim_bus/modules_only.h"

#include <chrono>
#include <cstdio>
#include <thread>

#include "firmware/protocol/codec.h"

namespace mrm::sim {

namespace {
bool send_retry(CanPort* port, const CanFrame& f) {
  for (int i = 0; i < 1000; ++i) {  // a full vcan queue is transient
    const CanTxResult r = port->hrt_send(f);
    if (r == CanTxResult::kOk) return true;
    if (r == CanTxResult::kError) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return false;
}
}  // namespace

ModulesRun run_modules_only(CanPort* port, Clock* clock, SimulatedModules* plant,
                            SimEndpoint* endpoint, MetricsAccumulator* metrics, CsvWriter* csv,
                            uint64_t cycles, MasterWait wait, const std::atomic<bool>* stop,
                            bool progress) {
  ModulesRun run;
  const int n = plant->joints();
  bool open = false;
  double tau[kMaxJoints] = {};
  CycleRecord rec;
  auto close = [&] {
    endpoint->close_cycle(tau);
    plant->apply(tau, nullptr, &rec);
    metrics->add(rec);
    csv->write(rec);
    open = false;
    ++run.cycles;
    if (progress && (run.cycles % 5000) == 0)
      std::fprintf(stderr, "\r  mrm-sim modules %8.1f s", rec.t);
  };
  int64_t last_sync = clock->hrt_now_ns();
  bool have_counter = false;
  uint32_t last_counter = 0;
  // The master's last SYNC is counter cycles-1: once that cycle is closed the
  // run is over, also when lost SYNCs left fewer cycles run (counting cycles
  // run waited for SYNCs the master never sends: tools/fault-matrix).
  auto last_closed = [&] { return have_counter && !open && last_counter + 1 >= cycles; };
  while (run.cycles < cycles && !stop->load() && !last_closed()) {
    const int64_t left =
        last_sync + (have_counter ? wait.between_ns : wait.first_ns) - clock->hrt_now_ns();
    if (left <= 0) {
      run.master_silent = true;
      break;
    }
    RxFrame rx;
    if (port->hrt_receive(&rx, std::min<int64_t>(left, 100'000'000)) != CanRxResult::kFrame)
      continue;
    const FrameKind k = classify(rx.frame.id);
    SyncMsg sync;
    if (k.type == MessageType::kSync &&
        decode_sync(rx.frame, &sync, endpoint->format()) == DecodeResult::kOk) {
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
        close();
        if (run.cycles >= cycles || last_counter >= cycles) break;
      }
      for (uint32_t c = gap_from; gap && c != sync.counter && run.cycles < cycles; ++c) {
        endpoint->sync_frame(c);
        ++run.lost_syncs;
        close();
      }
      if (run.cycles >= cycles) break;
      endpoint->sync_frame(sync.counter);  // opens the cycle (the frame is the master's)
      open = true;
      for (int i = 0; i < n; ++i) {
        const SensorReading& s = plant->reading(i);
        CanFrame f;
        if (endpoint->sensor_frame(i, sync.counter, s.encoder_rad, s.tau_sensor_nm, &f) &&
            !send_retry(port, f))
          ++run.tx_fail;
      }
      continue;
    }
    if (k.type == MessageType::kNmt || k.type == MessageType::kHeartbeat) continue;
    endpoint->on_frame(rx.frame);
    if (open && endpoint->all_commands()) close();
  }
  if (progress) std::fprintf(stderr, "\r%60s\r", "");
  return run;
}

}  // namespace mrm::sim
