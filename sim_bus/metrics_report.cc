// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/metrics_report.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

namespace mrm::lab {

bool write_file_atomic(const std::string& path, const std::string& text, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) {
      *error = "cannot create " + tmp + ": " + std::strerror(errno);
      return false;
    }
    f << text;
    if (!f.good()) {
      *error = "write error on " + tmp;
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = "cannot rename " + tmp + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

nlohmann::json joint_metrics_json(const sim::JointMetrics& m) {
  nlohmann::json events = nlohmann::json::array();
  for (const sim::EventMetrics& e : m.events) {
    events.push_back({{"kind", e.kind},
                      {"start_s", e.start_s},
                      {"end_s", e.end_s},
                      {"peak_abs_pos_err_rad", e.peak_abs_pos_err_rad},
                      {"peak_abs_vel_err_rad_s", e.peak_abs_vel_err_rad_s},
                      {"recovery_s", e.recovery_s}});
  }
  nlohmann::json j = {{"joint", m.joint}, {"events", events}};
  for (const sim::MetricInfo& k : sim::joint_metric_table()) j[k.name] = m.*(k.member);
  return j;
}

bool write_metrics_json(const std::string& path, const std::vector<sim::RunResult>& runs,
                        const RunContext& ctx, std::string* error) {
  nlohmann::json list = nlohmann::json::array();
  for (const sim::RunResult& r : runs) {
    const sim::Situation& s = ctx.bench->situations.at(r.situation);
    const auto& params = ctx.bench->control.at(s.condition);
    for (const sim::JointMetrics& m : r.joints) {
      const control::JointControlParams& p = params[m.joint - 1];
      nlohmann::json row = joint_metrics_json(m);
      row.update({
          {"situation", r.situation},
          {"controller", r.controller},
          {"condition", s.condition},
          {"realtime_factor", r.realtime_factor},
          {"simulated_s", r.simulated_s},
          {"wall_s", r.wall_s},
          {"seed", r.seed},
          {"period_s", p.period_s},
          {"eso_omega0_rad_s", p.eso_omega0_rad_s},
          {"disturbance_mode",
           ctx.bench->plant.disturbance_mode == sim::DisturbanceMode::kA ? "A" : "B"},
          {"sensor_model",
           ctx.bench->plant.sensor_model == sim::SensorModel::kRigid ? "rigid" : "spring"},
          {"substeps_per_cycle", ctx.bench->plant.substeps_per_cycle},
          {"bus", ctx.bus},
          {"warnings", r.warnings},
          {"anomalies", r.anomalies},
          {"bench", ctx.bench->source},
      });
      list.push_back(row);
    }
  }
  return write_file_atomic(path, list.dump(2) + "\n", error);
}

std::string metrics_table(const std::vector<sim::RunResult>& runs) {
  std::string out;
  char line[512];
  const char* head = "%-11s %-13s %2s %10s %10s %11s %10s %10s %9s %7s %10s %8s\n";
  std::snprintf(line, sizeof line, head, "situation", "controller", "j", "max|e|", "rms e",
                "quiet|ev|", "p99|ev|", "rms ev", "TV", "sat", "osc", "RTF");
  out += line;
  std::snprintf(line, sizeof line, head, "", "", "", "rad", "rad", "rad/s", "rad/s", "rad/s",
                "Nm/s", "frac", "rad/s", "x");
  out += line;
  for (const sim::RunResult& r : runs) {
    for (const sim::JointMetrics& m : r.joints) {
      std::snprintf(line, sizeof line,
                    "%-11s %-13s %2d %10.3e %10.3e %11.3e %10.3e %10.3e %9.3f %7.4f %10.3e %8.0f\n",
                    r.situation.c_str(), r.controller.c_str(), m.joint, m.max_abs_pos_err_rad,
                    m.rms_pos_err_rad, m.max_abs_vel_err_quiet_rad_s, m.p99_abs_vel_err_rad_s,
                    m.rms_vel_err_rad_s, m.torque_tv_nm_s, m.saturation_fraction, m.osc_rms_rad_s,
                    r.realtime_factor);
      out += line;
    }
  }
  return out;
}

}  // namespace mrm::lab
