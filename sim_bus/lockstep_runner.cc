// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/lockstep_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "firmware/module/joint_module.h"
#include "master/master_counters.h"
#include "sim_bus/bench_auth.h"
#include "sim_bus/csv_writer.h"
#include "sim_bus/direct_port.h"
#include "sim_bus/sim_bus_counters.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"

namespace mrm::sim {

namespace {
// The bench master's NMT start (node 0 = all), after cycle 0 has shown every
// joint a sensor sample: the same moment as mrm-sim on the bus.
void start_all(std::vector<std::unique_ptr<module::JointModule>>* joints, BusFormat fmt,
               SimEndpoint* endpoint) {
  CanFrame f;
  encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &f, fmt);
  if (endpoint->authenticating()) endpoint->hrt_sign_nmt(&f);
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
  for (int i = 0; i < n; ++i) endpoint.set_torque_limit(i, plant.torque_limit_nm(i));
  if (bench.bus.authenticate && !enable_bench_auth(bench, &endpoint, &res.error)) {
    res.ok = false;
    return res;
  }
  FrameLoss loss(spec.loss);
  LossyLink<SimEndpoint> link(&endpoint, &loss);
  TapLink<LossyLink<SimEndpoint>> tap(&link, spec.intruder);
  DirectPort<TapLink<LossyLink<SimEndpoint>>> port(&tap);
  std::vector<CanFrame> intruded;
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
    if (spec.intruder != nullptr) {
      if (!sync_lost) spec.intruder->hear(sync);
      intruded.clear();
      spec.intruder->act(cycle, &intruded);
      for (const CanFrame& f : intruded) {
        for (auto& j : joints) j->hrt_handle_frame(f);
        endpoint.hrt_on_frame(f);
      }
    }
    for (int i = 0; i < n && !sync_lost; ++i) {
      const SensorReading& s = plant.reading(i);
      CanFrame f;
      if (s.has_motor_encoder) {  // the motor encoder's frame first (wire_table.h, MOTOR)
        endpoint.hrt_motor_frame(i, cycle, s.theta_rad, &f);
        if (!loss.lose_sensor()) joints[i]->hrt_handle_frame(f);
      }
      const bool sent = endpoint.hrt_sensor_frame(i, cycle, s.encoder_rad, s.tau_sensor_nm, &f);
      if (sent && spec.intruder != nullptr) spec.intruder->hear(f);
      if (sent && !loss.lose_sensor()) joints[i]->hrt_handle_frame(f);
      // In-process the sensor deadline is now: a cycle without a valid
      // sample runs on held data at once.
      if (joints[i]->cycle_pending()) joints[i]->hrt_run_cycle();
    }
    if (k == 0) start_all(&joints, bench.bus.format, &endpoint);
    endpoint.hrt_close_cycle(tau);
    for (int i = 0; i < n; ++i) x3[i] = joints[i]->last_output().x3;
    plant.hrt_apply(tau, x3, &rec);
    for (int i = 0; i < n; ++i) {
      rec.joint[i].contact = joints[i]->contact_report();
      rec.joint[i].yield_weight = joints[i]->yield_policy().weight();
    }
    for (int i = 0; i < n && res.first_fault_s < 0; ++i) {
      if (joints[i]->counters().faults) res.first_fault_s = rec.t;
    }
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

namespace {
// The names of the anomaly rows a visit passes, each once.
template <typename Visit>
std::vector<std::string> anomaly_names(Visit visit) {
  std::vector<std::string> names;
  visit([&names](const CounterInfo& k, uint64_t) {
    if (k.kind == CounterKind::kAnomaly &&
        std::find(names.begin(), names.end(), k.name) == names.end())
      names.emplace_back(k.name);
  });
  return names;
}
// The anomaly rows' values into *m.
template <typename Counters>
void put_anomalies(const Counters& c, std::map<std::string, uint64_t>* m) {
  for_each_counter(c, [m](const CounterInfo& k, uint64_t v) {
    if (k.kind == CounterKind::kAnomaly) (*m)[k.name] = v;
  });
}
}  // namespace

const std::vector<std::string>& joint_anomaly_names() {
  static const std::vector<std::string> k = anomaly_names(
      [](auto f) { module::for_each_joint_counter(module::ModuleCounters{}, CanCounters{}, f); });
  return k;
}
const std::vector<std::string>& sim_anomaly_names() {
  static const std::vector<std::string> k =
      anomaly_names([](auto f) { for_each_sim_counter(EndpointCounters{}, SimBusCounters{}, f); });
  return k;
}
const std::vector<std::string>& master_anomaly_names() {
  static const std::vector<std::string> k = anomaly_names([](auto f) {
    for (const CounterInfo& r : master::kMasterCounterRows) f(r, 0);
  });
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
  // What only a bus has stays 0: the joints' sockets, the simulator's bus
  // (timeouts, several buses, lost and repeated SYNCs), the master's counts
  // (mrm-master on a bus; the runner is its own master).
  for (size_t i = 0; i < modules.size(); ++i) {
    std::map<std::string, uint64_t>& j = a["joint" + std::to_string(i + 1)];
    j = zeros(joint_anomaly_names());
    put_anomalies(modules[i], &j);
  }
  std::map<std::string, uint64_t>& s = a["sim"];
  s = zeros(sim_anomaly_names());
  put_anomalies(e, &s);
  a["master"] = zeros(master_anomaly_names());
  return a;
}

}  // namespace mrm::sim
