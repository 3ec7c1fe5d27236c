#include "sim_bus/lockstep_runner.h"

#include <chrono>
#include <cmath>
#include <memory>

#include "firmware/module/joint_module.h"
#include "sim_bus/csv_writer.h"
#include "sim_bus/direct_port.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"

namespace mrm::sim {

namespace {
// The bench master's NMT start (node 0 = all), after cycle 0 has shown every
// joint a sensor sample: the same moment as mrm-sim on the bus.
void start_all(std::vector<std::unique_ptr<module::JointModule>>* joints, BusFormat fmt) {
  CanFrame f;
  encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &f, fmt);
  for (auto& j : *joints) j->hrt_handle_frame(f);
}
}  // namespace

RunResult run_lockstep(const RunSpec& spec) {
  const auto t_start = std::chrono::steady_clock::now();
  RunResult res;
  const BenchConfig& bench = *spec.bench;
  const Situation& sit = *spec.situation;
  res.situation = sit.name;
  res.controller = control::to_string(spec.controller);
  res.seed = spec.seed;
  const double duration = spec.duration_s > 0 ? spec.duration_s : sit.duration_s;
  SimulatedModules plant(bench, sit, spec.seed);
  const int n = plant.joints();
  // The frames travel exactly as on the bus (same codec, same quantization),
  // delivered by direct calls instead of a CAN socket.
  SimEndpoint endpoint(n, bench.amplifier_watchdog_cycles, bench.bus.format);
  FrameLoss loss(spec.loss);
  LossyLink<SimEndpoint> link(&endpoint, &loss);
  DirectPort<LossyLink<SimEndpoint>> port(&link);
  std::vector<std::unique_ptr<module::JointModule>> joints;
  for (int i = 0; i < n; ++i) {
    joints.push_back(std::make_unique<module::JointModule>(
        joint_module_config(bench, sit, i, spec.controller), &port));
    joints[i]->boot();
  }
  CsvWriter csv;
  if (!spec.csv_path.empty() && !csv.open(spec.csv_path, n, &res.error)) {
    res.ok = false;
    return res;
  }
  MetricsAccumulator metrics(n, plant.period_s(), plant.disturbance().windows());
  const uint64_t cycles = static_cast<uint64_t>(std::llround(duration / plant.period_s()));
  metrics.reserve(cycles);
  double tau[kMaxJoints] = {}, x3[kMaxJoints] = {};
  CycleRecord rec;
  for (uint64_t k = 0; k < cycles; ++k) {
    const uint32_t cycle = static_cast<uint32_t>(k);
    loss.set_cycle(cycle);
    const CanFrame sync = endpoint.hrt_sync_frame(cycle);
    // A lost SYNC opens no cycle anywhere: no SENSOR frame, no command, the
    // amplifier holds its torque over the period (mrm-sim --modules-only).
    const bool sync_lost = loss.lose_sync();
    for (auto& j : joints) {
      if (!sync_lost) j->hrt_handle_frame(sync);
    }
    for (int i = 0; i < n && !sync_lost; ++i) {
      const SensorReading& s = plant.reading(i);
      CanFrame f;
      if (endpoint.hrt_sensor_frame(i, cycle, s.encoder_rad, s.tau_sensor_nm, &f) &&
          !loss.lose_sensor())
        joints[i]->hrt_handle_frame(f);
      // In-process the sensor deadline is now: a cycle without a valid
      // sample runs on held data at once.
      if (joints[i]->cycle_pending()) joints[i]->hrt_run_cycle();
    }
    if (k == 0) start_all(&joints, bench.bus.format);
    endpoint.hrt_close_cycle(tau);
    for (int i = 0; i < n; ++i) x3[i] = joints[i]->last_output().x3;
    plant.hrt_apply(tau, x3, &rec);
    metrics.add(rec);
    if (spec.on_record) spec.on_record(rec);
    if (!spec.csv_path.empty()) csv.hrt_write(rec);
    if (spec.progress && (k % spec.progress_every) == 0) spec.progress(rec.t, duration);
  }
  if (!csv.close(&res.error)) {
    res.ok = false;
    return res;
  }
  res.joints = metrics.finish();
  res.cycles = cycles;
  res.simulated_s = static_cast<double>(cycles) * plant.period_s();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  res.realtime_factor = res.wall_s > 0 ? res.simulated_s / res.wall_s : 0.0;
  res.endpoint = endpoint.counters();
  res.lost = loss.counters();
  for (auto& j : joints) res.modules.push_back(j->counters());
  res.anomalies = bus_anomalies(res.modules, res.endpoint);
  return res;
}

const std::vector<std::string>& joint_anomaly_names() {
  static const std::vector<std::string> k = {
      "held_cycles",   "late",          "rejected_frames", "tx_failures", "faults",
      "rx_overflow",   "tx_queue_full", "tx_errors",       "bus_off",     "stale_syncs",
      "sync_restarts", "late_syncs",    "missed_periods"};
  return k;
}
const std::vector<std::string>& sim_anomaly_names() {
  static const std::vector<std::string> k = {
      "late",      "rejected",    "missed",          "watchdog_trips", "lockstep_timeouts",
      "tx_fail",   "rx_overflow", "sync_mismatches", "sync_overflows", "repeated_syncs",
      "lost_syncs"};
  return k;
}
const std::vector<std::string>& master_anomaly_names() {
  static const std::vector<std::string> k = {"lockstep_timeouts", "sync_tx_failures",
                                             "nmt_tx_failures"};
  return k;
}

std::map<std::string, std::map<std::string, uint64_t>> bus_anomalies(
    const std::vector<module::ModuleCounters>& modules, const EndpointCounters& e) {
  std::map<std::string, std::map<std::string, uint64_t>> a;
  auto zeros = [](const std::vector<std::string>& names) {
    std::map<std::string, uint64_t> m;
    for (const std::string& n : names) m[n] = 0;
    return m;
  };
  for (size_t i = 0; i < modules.size(); ++i) {
    const module::ModuleCounters& c = modules[i];
    std::map<std::string, uint64_t>& j = a["joint" + std::to_string(i + 1)];
    j = zeros(joint_anomaly_names());  // socket overflows, tx queue and errors: a bus's
    j["held_cycles"] = c.held_cycles;
    j["late"] = c.late;
    j["rejected_frames"] = c.rejected_frames;
    j["tx_failures"] = c.tx_failures;
    j["faults"] = c.faults;
    j["bus_off"] = c.bus_off;
    j["stale_syncs"] = c.stale_syncs;
    j["sync_restarts"] = c.sync_restarts;
    j["late_syncs"] = c.late_syncs;
    j["missed_periods"] = c.missed_periods;
  }
  // The rest are a bus's: timeouts, sockets, several buses (arm_ports/multi_can_port.h),
  // lost and repeated SYNCs.
  std::map<std::string, uint64_t>& s = a["sim"];
  s = zeros(sim_anomaly_names());
  s["late"] = e.late;
  s["rejected"] = e.rejected;
  s["missed"] = e.missed;
  s["watchdog_trips"] = e.watchdog_trips;
  // The bus master's counts (mrm-master on a bus; the runner is its own master).
  a["master"] = zeros(master_anomaly_names());
  return a;
}

}  // namespace mrm::sim
