// SPDX-License-Identifier: Apache-2.0
#include "lab/bus_results.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lab/child_process.h"

namespace mrm::lab {

namespace {

namespace fs = std::filesystem;

// Every nonzero count of a process's stats that a clean lock-step run never
// has, into *anomalies and one warning each.
void take_anomalies(const std::string& who, const nlohmann::json& stats,
                    const std::vector<std::string>& keys,
                    std::map<std::string, uint64_t>* anomalies,
                    std::vector<std::string>* warnings) {
  for (const std::string& k : keys) {
    const uint64_t v =
        stats.contains(k) && stats[k].is_number_unsigned() ? stats[k].get<uint64_t>() : 0;
    (*anomalies)[k] = v;
    if (!stats.contains(k)) warnings->push_back(who + ": its stats have no " + k);
    if (v) warnings->push_back(who + ": " + k + " = " + std::to_string(v));
  }
}

}  // namespace

bool merge_x3(const std::string& sim_csv, const std::vector<std::string>& joint_logs,
              const std::string& out_csv, std::vector<std::string>* warnings, std::string* error) {
  std::vector<uint64_t> missing(joint_logs.size(), 0);
  std::vector<std::map<uint64_t, std::string>> x3(joint_logs.size());
  for (size_t j = 0; j < joint_logs.size(); ++j) {
    std::ifstream f(joint_logs[j]);
    if (!f) {
      *error = "missing joint telemetry " + joint_logs[j];
      return false;
    }
    std::string line;
    std::getline(f, line);  // header: cycle,t,q_meas,tau_f_meas,tau_cmd,x1,x2,x3,...
    while (std::getline(f, line)) {
      std::vector<std::string> cols;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
      if (cols.size() < 8) continue;
      x3[j][std::stoull(cols[0])] = cols[7];
    }
  }
  std::ifstream in(sim_csv);
  std::ofstream out(out_csv + ".tmp");
  if (!in || !out) {
    *error = "cannot merge " + sim_csv;
    return false;
  }
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  uint64_t cycle = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
    for (size_t j = 0; j < joint_logs.size(); ++j) {
      const size_t col =
          1 + 8 * j + 6;  // t, then q,q_des,qdot,qdot_des,tau,tau_f,x3,dist per joint
      auto it = x3[j].find(cycle);
      if (it == x3[j].end()) ++missing[j];
      if (col < cols.size() && it != x3[j].end()) {
        // The joint logs %.17g (exact); print the shortest round trip like CsvWriter.
        char buf[64];
        char* end = std::to_chars(buf, buf + sizeof buf, std::stod(it->second)).ptr;
        cols[col].assign(buf, end);
      }
    }
    for (size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c];
    out << "\n";
    ++cycle;
  }
  out.close();
  for (size_t j = 0; j < missing.size(); ++j) {
    if (missing[j]) {
      warnings->push_back("joint " + std::to_string(j + 1) + ": telemetry has no x3 for " +
                          std::to_string(missing[j]) + " cycles (samples dropped?)");
    }
  }
  if (!out.good() || std::rename((out_csv + ".tmp").c_str(), out_csv.c_str()) != 0) {
    *error = "cannot write " + out_csv;
    return false;
  }
  return true;
}

bool read_sim_metrics(const BusRunSpec& spec, const BusRunFiles& files, sim::RunResult* result,
                      std::string* error) {
  const std::string& work = files.work;
  std::ifstream mf(work + "/metrics.json");
  nlohmann::json list = nlohmann::json::parse(mf, nullptr, false);
  if (list.is_discarded() || !list.is_array() || list.empty()) {
    *error = "unreadable " + work + "/metrics.json";
    return false;
  }
  result->situation = spec.situation;
  result->controller = spec.controller;
  for (const auto& j : list) {
    sim::JointMetrics m;
    m.joint = j["joint"];
    for (const sim::MetricInfo& k : sim::joint_metric_table()) {
      if (k.member == &sim::JointMetrics::eso_disturbance_corr) continue;  // below
      if (!j.contains(k.name) || !j[k.name].is_number()) {
        *error = work + "/metrics.json: joint " + std::to_string(m.joint) + ": no number '" +
                 k.name + "'";
        return false;
      }
      m.*(k.member) = j[k.name];
    }
    m.eso_disturbance_corr = std::numeric_limits<double>::quiet_NaN();
    for (const auto& e : j["events"]) {
      sim::EventMetrics em;
      em.kind = e["kind"];
      em.start_s = e["start_s"];
      em.end_s = e["end_s"];
      em.peak_abs_pos_err_rad = e["peak_abs_pos_err_rad"];
      em.peak_abs_vel_err_rad_s = e["peak_abs_vel_err_rad_s"];
      em.recovery_s = e["recovery_s"];
      m.events.push_back(em);
    }
    result->joints.push_back(m);
    result->realtime_factor = j["realtime_factor"];
    result->simulated_s = j["simulated_s"];
    result->wall_s = j["wall_s"];
    result->seed = j["seed"];
  }
  return true;
}

void take_process_stats(const BusRunSpec& spec, const BusRunFiles& files, sim::RunResult* result) {
  const std::string& work = files.work;
  // What each process counted. Anything a clean lock-step run never has is
  // an anomaly: warned, written to metrics.json, and the work folder stays.
  // The names: sim_bus/lockstep_runner.h (the in-process run reports the same).
  const std::vector<std::string>& joint_keys = sim::joint_anomaly_names();
  // One process's stats file: its counters taken, or a warning that it wrote none.
  const auto take_process = [&](const char* file, const char* who, const char* program,
                                const std::vector<std::string>& names) {
    std::ifstream in(work + "/" + file);
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      result->warnings.push_back(std::string(program) + ": no stats written");
      return nlohmann::json();
    }
    take_anomalies(who, j, names, &result->anomalies[who], &result->warnings);
    return j;
  };
  for (int i = 1; i <= spec.joints; ++i) {
    const std::string who = "joint" + std::to_string(i), name = "joint " + std::to_string(i);
    const nlohmann::json j =
        take_process((who + ".json").c_str(), who.c_str(), name.c_str(), joint_keys);
    if (j.is_object() && j.value("fault", "none") != "none")
      result->warnings.push_back(name + " ended in fault " + j.value("fault", std::string("?")));
  }
  take_process("sim.json", "sim", "mrm-sim", sim::sim_anomaly_names());
  const nlohmann::json master_stats =
      take_process("master.json", "master", "mrm-master", sim::master_anomaly_names());
  if (master_stats.is_object() && master_stats.value("phase", "") != "running")
    result->warnings.push_back("mrm-master ended " + master_stats.value("phase", std::string("?")) +
                               ", not running");
}

void check_recordings(const BusRunSpec& spec, const BusRunFiles& files, sim::RunResult* result) {
  for (size_t b = 0; files.record && b < spec.ifaces.size(); ++b) {
    // The last line: "mrm-trace record: N frames to F (D dropped by the kernel)"
    const std::string rlog = files.record_log(b);
    const std::string rl = read_text(rlog);
    unsigned long long frames = 0, dropped = 0;
    const size_t at = rl.rfind("mrm-trace record: ");
    if (at == std::string::npos || !fs::exists(files.bus_logs[b]) ||
        std::sscanf(rl.c_str() + at, "mrm-trace record: %llu frames to %*s (%llu dropped", &frames,
                    &dropped) != 2) {
      result->warnings.push_back("the recording of " + spec.ifaces[b] + " failed:" + tail(rlog));
    } else if (dropped) {
      result->warnings.push_back("the recording of " + spec.ifaces[b] + " lost " +
                                 std::to_string(dropped) + " frames (kernel drops)");
    }
  }
}

}  // namespace mrm::lab
