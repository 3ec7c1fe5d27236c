#include "sim_bus/lockstep_runner.h"

#include <chrono>
#include <cmath>
#include <memory>

#include "firmware/control/controller_slot.h"
#include "sim_bus/csv_writer.h"
#include "sim_bus/simulated_modules.h"

namespace mrm::sim {

RunResult run_lockstep(const RunSpec& spec) {
  const auto t_start = std::chrono::steady_clock::now();
  RunResult res;
  const BenchConfig& bench = *spec.bench;
  const Situation& sit = *spec.situation;
  res.situation = sit.name;
  res.controller = control::to_string(spec.controller);
  res.seed = spec.seed;
  const double duration = spec.duration_s > 0 ? spec.duration_s : sit.duration_s;
  SimulatedModules modules(bench, sit, spec.seed);
  const int n = modules.joints();
  const auto& params = bench.control.at(sit.condition);
  std::vector<std::unique_ptr<control::ControllerSlot>> slots;
  for (int i = 0; i < n; ++i) {
    slots.push_back(std::make_unique<control::ControllerSlot>(params[i], spec.controller));
    const SensorReading& s = modules.reading(i);
    slots[i]->get().reset({s.encoder_rad, s.tau_sensor_nm}, modules.trajectory(i).evaluate(0.0));
  }
  CsvWriter csv;
  if (!spec.csv_path.empty() && !csv.open(spec.csv_path, n, &res.error)) {
    res.ok = false;
    return res;
  }
  MetricsAccumulator metrics(n, modules.period_s(), modules.disturbance().windows());
  const uint64_t cycles = static_cast<uint64_t>(std::llround(duration / modules.period_s()));
  double tau[kMaxJoints] = {}, x3[kMaxJoints] = {};
  CycleRecord rec;
  for (uint64_t k = 0; k < cycles; ++k) {
    const double t = modules.time_s();
    for (int i = 0; i < n; ++i) {
      const SensorReading& s = modules.reading(i);
      const control::ControlOutput out =
          slots[i]->get().step({s.encoder_rad, s.tau_sensor_nm}, modules.trajectory(i).evaluate(t));
      tau[i] = out.finite ? out.tau_applied_nm : 0.0;
      x3[i] = out.x3;
    }
    modules.apply(tau, x3, &rec);
    metrics.add(rec);
    if (!spec.csv_path.empty()) csv.write(rec);
    if (spec.progress && (k % spec.progress_every) == 0) spec.progress(t, duration);
  }
  if (!csv.close(&res.error)) {
    res.ok = false;
    return res;
  }
  res.joints = metrics.finish();
  res.cycles = cycles;
  res.simulated_s = static_cast<double>(cycles) * modules.period_s();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  res.realtime_factor = res.wall_s > 0 ? res.simulated_s / res.wall_s : 0.0;
  return res;
}

}  // namespace mrm::sim
