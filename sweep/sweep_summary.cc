// SPDX-License-Identifier: Apache-2.0
#include "sweep/sweep_summary.h"

#include <cstdio>
#include <map>
#include <tuple>

#include "sim_bus/metrics_report.h"

namespace mrm::lab {

namespace {

using nlohmann::json;

json bench_json(const SweepBench& b) {
  const sim::PlantParams& p = b.config.plant;
  json gains = json::array();
  for (int i = 0; i < p.n; ++i) gains.push_back(p.joints[i].disturbance_gain);
  return {
      {"name", b.name},
      {"path", b.path},
      {"title", b.config.name},
      {"joints", p.n},
      {"period_s", b.config.period_s},
      {"disturbance_mode", p.disturbance_mode == sim::DisturbanceMode::kA ? "A" : "B"},
      {"disturbance_gain", gains},
      {"sensor_model", p.sensor_model == sim::SensorModel::kRigid ? "rigid" : "spring"},
      {"substeps_per_cycle", p.substeps_per_cycle},
      {"reference", b.reference},
  };
}

// What a run's counters say beyond the metrics: a fault, held cycles, lost
// commands. The in-process runner leaves RunResult::warnings to its callers.
std::vector<std::string> run_warnings(const sim::RunResult& r) {
  std::vector<std::string> w = r.warnings;
  for (size_t i = 0; i < r.modules.size(); ++i) {
    const module::ModuleCounters& c = r.modules[i];
    const std::string j = "joint " + std::to_string(i + 1) + ": ";
    if (c.faults) w.push_back(j + std::to_string(c.faults) + " fault(s): the run is not valid");
    if (c.held_cycles) w.push_back(j + std::to_string(c.held_cycles) + " cycles on held data");
  }
  if (r.endpoint.missed) {
    w.push_back(std::to_string(r.endpoint.missed) + " joint-cycles without a command");
  }
  return w;
}

double quiet(const json& j) { return j.at("max_abs_vel_err_quiet_rad_s").get<double>(); }
double tv(const json& j) { return j.at("torque_tv_nm_s").get<double>(); }
double max_e(const json& j) { return j.at("max_abs_pos_err_rad").get<double>(); }
// a / b, or null where b is 0 (a ratio of nothing says nothing).
json ratio(double a, double b) { return b > 0 ? json(a / b) : json(nullptr); }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string md_escape(const std::string& s) {
  std::string out;
  for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}
std::string fmt_ratio(const json& v) { return v.is_number() ? fmt("%.2f", v.get<double>()) : "-"; }

struct Column {
  const char* head;
  const char* unit;
  int width;
};
const Column kColumns[] = {
    {"bench", "", -24},          {"situation", "", -11},
    {"controller", "", -13},     {"j", "", 2},
    {"max|e|", "rad", 10},       {"quiet|ev|", "rad/s", 10},
    {"p99|ev|", "rad/s", 10},    {"TV", "Nm/s", 9},
    {"sat", "frac", 7},          {"osc", "rad/s", 10},
    {"sgn/adrc quiet", "", 14},  {"sgn/adrc TV", "", 11},
    {"adrc/sgn max|e|", "", 15},
};

using JointKey = std::tuple<std::string, std::string, int>;  // bench, situation, joint
JointKey joint_key(const json& run, const json& joint) {
  return {run.at("bench").get<std::string>(), run.at("situation").get<std::string>(),
          joint.at("joint").get<int>()};
}

// The table's cells, one vector per row, from the summary.
std::vector<std::vector<std::string>> table_rows(const json& s) {
  std::map<JointKey, json> ratios;
  for (const json& r : s.at("ratios")) ratios[joint_key(r, r)] = r;
  std::vector<std::vector<std::string>> rows;
  for (const json& run : s.at("runs")) {
    for (const json& j : run.at("joints")) {
      std::vector<std::string> row = {
          run.at("bench").get<std::string>(),
          run.at("situation").get<std::string>(),
          run.at("controller").get<std::string>(),
          std::to_string(j.at("joint").get<int>()),
          fmt("%.3e", max_e(j)),
          fmt("%.3e", quiet(j)),
          fmt("%.3e", j.at("p99_abs_vel_err_rad_s").get<double>()),
          fmt("%.3f", tv(j)),
          fmt("%.4f", j.at("saturation_fraction").get<double>()),
          fmt("%.3e", j.at("osc_rms_rad_s").get<double>()),
      };
      const auto it = ratios.find(joint_key(run, j));
      if (run.at("controller") == "adrc" && it != ratios.end()) {
        row.push_back(fmt_ratio(it->second.at("quiet_vel_sgn_over_adrc")));
        row.push_back(fmt_ratio(it->second.at("tv_sgn_over_adrc")));
        row.push_back(fmt_ratio(it->second.at("max_e_adrc_over_sgn")));
      } else {
        row.insert(row.end(), {"", "", ""});
      }
      if (!run.at("warnings").empty()) row[2] += "!";  // see the run's warnings
      rows.push_back(row);
    }
  }
  return rows;
}

// One run's figures and facts (a window's rerun: with window_s).
json run_json(const SweepBench& b, const SweepRun& r) {
  const sim::Situation& sit = b.config.situations.at(r.situation);
  json joints = json::array();
  for (const sim::JointMetrics& m : r.result.joints) joints.push_back(joint_metrics_json(m));
  uint64_t faults = 0;
  for (const module::ModuleCounters& c : r.result.modules) faults += c.faults;
  json j = {
      {"bench", b.name},
      {"situation", r.situation},
      {"controller", control::to_string(r.controller)},
      {"condition", sit.condition},
      {"seed", r.result.seed},
      {"simulated_s", r.result.simulated_s},
      {"wall_s", r.result.wall_s},
      {"realtime_factor", r.result.realtime_factor},
      {"ok", r.result.ok},
      {"error", r.result.error},
      {"faults", faults},  // joint-module faults: a faulted run's figures are not the law's
      {"first_fault_s", r.result.first_fault_s < 0 ? json(nullptr) : json(r.result.first_fault_s)},
      {"warnings", run_warnings(r.result)},
      {"joints", joints},
  };
  if (r.duration_s > 0) j["window_s"] = r.duration_s;
  return j;
}

}  // namespace

json sweep_summary(const std::vector<SweepBench>& benches, const std::vector<SweepRun>& runs,
                   const SweepMeta& meta, const std::vector<SweepRun>& before_fault) {
  json out;
  out["tool"] = "mrm-lab sweep";
  out["situations"] = meta.situations;
  out["controllers"] = meta.controllers;
  out["duration_s"] = meta.duration_s > 0 ? json(meta.duration_s) : json(nullptr);
  out["seed_override"] = meta.seed ? json(meta.seed) : json(nullptr);
  out["settle_s"] = meta.settle_s;
  out["jobs"] = meta.jobs;
  out["wall_s"] = meta.wall_s;
  json left = json::array();
  for (const auto& [bench, why] : meta.left_out)
    left.push_back({{"bench", bench}, {"reason", why}});
  out["left_out"] = left;
  json bl = json::array();
  for (const SweepBench& b : benches) bl.push_back(bench_json(b));
  out["benches"] = bl;
  json rl = json::array();
  // (bench, situation) -> controller -> joints, for the ratios below.
  std::map<std::pair<std::string, std::string>, std::map<std::string, json>> by_case;
  for (const SweepRun& r : runs) {
    const SweepBench& b = benches[r.bench];
    rl.push_back(run_json(b, r));
    const json& joints = rl.back().at("joints");
    by_case[{b.name, r.situation}][control::to_string(r.controller)] = joints;
  }
  out["runs"] = rl;
  json wl = json::array();
  for (const SweepRun& r : before_fault) wl.push_back(run_json(benches[r.bench], r));
  out["before_fault"] = wl;
  json ratios = json::array();
  for (const auto& [key, ctl] : by_case) {
    const auto a = ctl.find("adrc"), s = ctl.find("baseline-sgn");
    if (a == ctl.end() || s == ctl.end()) continue;
    for (size_t i = 0; i < a->second.size() && i < s->second.size(); ++i) {
      const json &ja = a->second[i], &js = s->second[i];
      ratios.push_back({
          {"bench", key.first},
          {"situation", key.second},
          {"joint", ja.at("joint")},
          {"quiet_vel_sgn_over_adrc", ratio(quiet(js), quiet(ja))},
          {"tv_sgn_over_adrc", ratio(tv(js), tv(ja))},
          {"max_e_adrc_over_sgn", ratio(max_e(ja), max_e(js))},
      });
    }
  }
  out["ratios"] = ratios;
  return out;
}

std::string sweep_table(const json& summary) {
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (size_t c = 0; c < cells.size(); ++c) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "%*s", kColumns[c].width, cells[c].c_str());
      out += (c ? " " : "") + std::string(buf);
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    out += "\n";
  };
  std::vector<std::string> head, unit;
  for (const Column& c : kColumns) {
    head.push_back(c.head);
    unit.push_back(c.unit);
  }
  line(head);
  line(unit);
  for (const auto& row : table_rows(summary)) line(row);
  return out;
}

std::string sweep_markdown(const json& summary) {
  std::string out =
      "# mrm-lab sweep\n\nBenches x situations x controllers; metrics on the true states from t "
      ">= " +
      fmt("%g", summary.at("settle_s").get<double>()) +
      " s. Ratios on the ADRC rows: baseline-sgn / ADRC of the quiet max|ė| and of the torque "
      "TV, ADRC / baseline-sgn of max|e|. A `!` after the controller: the run has warnings "
      "(summary.json).\n\n| ";
  for (const Column& c : kColumns) {
    out += md_escape(c.head) + (*c.unit ? std::string(" ") + c.unit : "") + " | ";
  }
  out += "\n|";
  for (const Column& c : kColumns) out += c.width < 0 ? "---|" : "---:|";
  out += "\n";
  for (const auto& row : table_rows(summary)) {
    out += "|";
    for (const std::string& cell : row) out += " " + md_escape(cell) + " |";
    out += "\n";
  }
  return out;
}

}  // namespace mrm::lab
