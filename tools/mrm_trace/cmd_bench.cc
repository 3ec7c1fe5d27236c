// SPDX-License-Identifier: Apache-2.0
// mrm-trace analyze / resim: a trace against the bench it was recorded on.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench_config/bench_loader.h"
#include "firmware/module/module_counters.h"
#include "firmware/util/counter_line.h"
#include "tools/mrm_trace/commands.h"
#include "trace/analyze.h"
#include "trace/resim.h"
#include "trace/synth.h"
#include "trace/trace_input.h"

namespace mrm::trace {

namespace {

// The module's counters a re-simulation reproduces from the frames alone (the
// driver's and the socket's are not in a trace), compared with the live
// joint's (mrm-joint --stats): rows of firmware/module/module_counters.h.
constexpr const char* kResimCounters[] = {"held_cycles", "late", "rejected_frames", "faults"};
constexpr bool all_module_counters() {
  for (const char* k : kResimCounters) {
    if (find_counter(module::kModuleCounterRows, k) == nullptr) return false;
  }
  return true;
}
static_assert(all_module_counters(), "kResimCounters: a name that is no module counter");
// The row's word in the printouts ("held"), else its name ("faults").
const char* resim_label(const char* name) {
  return display_name(*find_counter(module::kModuleCounterRows, name));
}

bool load(const char* cmd, const BenchArgs& b, sim::BenchConfig* bench, const sim::Situation** sit,
          control::ControllerKind* kind) {
  std::string error;
  *sit = config::load_bench_situation(b.config, b.situation, bench, &error);
  if (!*sit) {
    std::fprintf(stderr, "mrm-trace %s: %s\n", cmd, error.c_str());
    return false;
  }
  if (!control::parse_controller_kind(b.controller.c_str(), kind)) {
    std::fprintf(stderr,
                 "mrm-trace %s: --controller %s: expected adrc, baseline-sgn or baseline-sat\n",
                 cmd, b.controller.c_str());
    return false;
  }
  return true;
}

nlohmann::json metrics_json(const AnalyzeResult& r, const AnalyzeArgs& a) {
  nlohmann::json joints = nlohmann::json::array();
  for (size_t i = 0; i < r.metrics.size(); ++i) {
    const sim::JointMetrics& m = r.metrics[i];
    const JointCounts& c = r.counts[i];
    joints.push_back({{"joint", m.joint},
                      {"max_abs_pos_err_rad", m.max_abs_pos_err_rad},
                      {"rms_pos_err_rad", m.rms_pos_err_rad},
                      {"max_abs_vel_err_rad_s", m.max_abs_vel_err_rad_s},
                      {"rms_vel_err_rad_s", m.rms_vel_err_rad_s},
                      {"torque_tv_nm_s", m.torque_tv_nm_s},
                      {"saturation_fraction", m.saturation_fraction},
                      {"sensor_frames", c.sensor},
                      {"command_frames", c.command},
                      {"missing_sensor_cycles", c.missing_sensor},
                      {"missing_command_cycles", c.missing_command},
                      {"invalid_frames", c.invalid}});
  }
  return {{"trace", a.file},
          {"situation", a.bench.situation},
          {"states",
           "measured on the bus: encoder position, backward-difference velocity "
           "(not the simulator's true states)"},
          {"settle_s", a.settle_s},
          {"cycles", r.cycles},
          {"t_first_s", r.t_first},
          {"t_last_s", r.t_last},
          {"joints", joints}};
}

// --expect: every listed metric must be <= its "max" (a regression) and
// >= max / better_factor (much better than the threshold: tighten it, as the
// moteus tests do, so a threshold never silently goes slack).
int check_expect(const nlohmann::json& got, const AnalyzeArgs& a) {
  std::ifstream f(a.expect);
  if (!f) {
    std::fprintf(stderr, "mrm-trace analyze: --expect %s: cannot open\n", a.expect.c_str());
    return 2;
  }
  nlohmann::json e;
  try {
    e = nlohmann::json::parse(f);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "mrm-trace analyze: --expect %s: %s\n", a.expect.c_str(), ex.what());
    return 2;
  }
  const double factor = e.value("better_factor", 2.0);
  if (!e.contains("runs") || !e["runs"].contains(a.expect_key)) {
    std::fprintf(stderr, "mrm-trace analyze: --expect %s has no runs.%s\n", a.expect.c_str(),
                 a.expect_key.c_str());
    return 2;
  }
  int failures = 0, checked = 0;
  for (const auto& ej : e["runs"][a.expect_key]["joints"]) {
    const int j = ej.at("joint").get<int>();
    const nlohmann::json* gj = nullptr;
    for (const auto& x : got["joints"]) {
      if (x["joint"].get<int>() == j) gj = &x;
    }
    if (!gj) {
      std::printf("FAIL joint %d: not in the trace\n", j);
      ++failures;
      continue;
    }
    for (const auto& [name, bound] : ej.items()) {
      if (name == "joint") continue;
      const double max = bound.at("max").get<double>();
      const double v = gj->at(name).get<double>();
      ++checked;
      const char* verdict = "ok  ";
      if (!(v <= max)) {
        verdict = "FAIL (worse than the threshold)";
        ++failures;
      } else if (max > 0 && v < max / factor) {
        verdict = "FAIL (more than x2 better: tighten the threshold, tests/data/regenerate.sh)";
        ++failures;
      }
      std::printf("%s joint %d %-24s %.4e  threshold %.4e (pass window %.4e .. %.4e)\n", verdict, j,
                  name.c_str(), v, max, max / factor, max);
    }
  }
  std::printf("%s: %d of %d checks failed\n", a.expect_key.c_str(), failures, checked);
  return failures ? 1 : 0;
}

}  // namespace

int run_analyze(const AnalyzeArgs& a) {
  sim::BenchConfig bench;
  const sim::Situation* sit = nullptr;
  control::ControllerKind kind;
  if (!load("analyze", a.bench, &bench, &sit, &kind)) return 2;
  std::string text, error;
  if (!read_input(a.file, &text, &error)) {
    std::fprintf(stderr, "mrm-trace analyze: %s\n", error.c_str());
    return 2;
  }
  AnalyzeSpec spec;
  spec.bench = &bench;
  spec.situation = sit;
  spec.seed = a.bench.seed;
  spec.settle_s = a.settle_s;
  spec.csv_path = a.csv;
  const auto t0 = std::chrono::steady_clock::now();
  const AnalyzeResult r = analyze(text, spec);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok) {
    std::fprintf(stderr, "mrm-trace analyze: %s:%s\n", a.file.c_str(),
                 r.error.c_str() + (r.error.rfind("line ", 0) == 0 ? 5 : 0));
    return 2;
  }
  std::printf("%s: %llu cycles, t = %.3f .. %.3f s, situation %s; metrics from t >= %.2f s\n",
              a.file.c_str(), static_cast<unsigned long long>(r.cycles), r.t_first, r.t_last,
              a.bench.situation.c_str(), a.settle_s);
  std::printf(
      "NOTE: MEASURED states as carried on the bus (encoder position quantized to 7.7e-6 rad,\n"
      "      velocity = backward difference of it), not the simulator's true states: the\n"
      "      velocity error includes quantization noise of up to 7.7e-3 rad/s.\n");
  std::printf("%2s %11s %11s %12s %12s %10s %7s %8s %8s %8s %8s\n", "j", "max|e| rad", "rms e rad",
              "max|ev| r/s", "rms ev r/s", "TV Nm/s", "sat", "sensor", "command", "no-sens",
              "no-cmd");
  for (size_t i = 0; i < r.metrics.size(); ++i) {
    const sim::JointMetrics& m = r.metrics[i];
    const JointCounts& c = r.counts[i];
    std::printf("%2d %11.3e %11.3e %12.3e %12.3e %10.4f %7.4f %8llu %8llu %8llu %8llu\n", m.joint,
                m.max_abs_pos_err_rad, m.rms_pos_err_rad, m.max_abs_vel_err_rad_s,
                m.rms_vel_err_rad_s, m.torque_tv_nm_s, m.saturation_fraction,
                static_cast<unsigned long long>(c.sensor),
                static_cast<unsigned long long>(c.command),
                static_cast<unsigned long long>(c.missing_sensor),
                static_cast<unsigned long long>(c.missing_command));
  }
  if (a.stats) {
    uint64_t frames = 0;
    for (const JointCounts& c : r.counts) frames += c.sensor + c.command;
    frames += r.cycles;
    std::fprintf(stderr, "analyze: %llu SYNC/SENSOR/COMMAND frames in %.3f s: %.2f M frames/s\n",
                 static_cast<unsigned long long>(frames), wall, frames / wall / 1e6);
  }
  const nlohmann::json j = metrics_json(r, a);
  if (!a.json.empty()) {
    std::ofstream f(a.json + ".tmp");
    f << j.dump(2) << "\n";
    f.close();
    if (!f.good() || std::rename((a.json + ".tmp").c_str(), a.json.c_str()) != 0) {
      std::fprintf(stderr, "mrm-trace analyze: cannot write %s\n", a.json.c_str());
      return 2;
    }
  }
  if (!a.expect.empty()) return check_expect(j, a);
  return 0;
}

int run_resim(const ResimArgs& a) {
  sim::BenchConfig bench;
  const sim::Situation* sit = nullptr;
  control::ControllerKind kind;
  if (!load("resim", a.bench, &bench, &sit, &kind)) return 2;
  if (a.joint > bench.plant.n) {
    std::fprintf(stderr, "mrm-trace resim: --joint %d: the bench has %d joints\n", a.joint,
                 bench.plant.n);
    return 2;
  }
  // The live joint's own count of what happened to it (mrm-joint --stats).
  nlohmann::json live;
  if (!a.joint_stats.empty()) {
    if (!a.joint) {
      std::fprintf(stderr, "mrm-trace resim: --joint-stats needs --joint (whose stats they are)\n");
      return 2;
    }
    std::ifstream f(a.joint_stats);
    live = nlohmann::json::parse(f, nullptr, false);
    for (const char* k : kResimCounters) {
      if (live.is_discarded() || !live.is_object() || !live.contains(k) ||
          !live[k].is_number_unsigned()) {
        std::fprintf(
            stderr, "mrm-trace resim: --joint-stats %s: %s\n", a.joint_stats.c_str(),
            live.is_discarded() ? "not JSON" : (std::string("no unsigned \"") + k + "\"").c_str());
        return 2;
      }
    }
  }
  std::string text, error;
  if (!read_input(a.file, &text, &error)) {
    std::fprintf(stderr, "mrm-trace resim: %s\n", error.c_str());
    return 2;
  }
  bool all_same = true;
  for (int j = a.joint ? a.joint : 1; j <= (a.joint ? a.joint : bench.plant.n); ++j) {
    ResimSpec spec;
    spec.bench = &bench;
    spec.situation = sit;
    spec.controller = kind;
    spec.joint = j;
    spec.model_driver = !a.no_timestamps;
    const ResimResult r = resim(text, spec);
    if (!r.ok) {
      std::fprintf(stderr, "mrm-trace resim: %s:%s\n", a.file.c_str(),
                   r.error.c_str() + (r.error.rfind("line ", 0) == 0 ? 5 : 0));
      return 2;
    }
    if (r.recorded == 0) {
      std::printf("joint %d: the trace has no COMMAND frame of joint %d: nothing to compare\n", j,
                  j);
      all_same = false;
      continue;
    }
    const module::ModuleCounters& c = r.counters;
    // The counters, against what the recording shows (STATUS page 0 carries
    // held and rejected, saturated at 255; EMCY the faults) and, when given,
    // against the live joint's own final counts.
    std::string counters_line;
    CounterLine resim_counters;
    for (const char* k : kResimCounters) resim_counters.add(resim_label(k), counter_value(c, k));
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "  resim counters:%s (driver model: "
                  "%llu held at the sensor deadline, %llu SYNC timeouts)\n"
                  "  recording: %llu STATUS (last: held=%u rejected=%u), %llu fault EMCY; resim "
                  "sent %llu STATUS, %llu EMCY\n",
                  resim_counters.c_str(), (unsigned long long)r.driver_held,
                  (unsigned long long)r.driver_sync_timeouts, (unsigned long long)r.recorded_status,
                  r.recorded_last_held, r.recorded_last_rejected,
                  (unsigned long long)r.recorded_fault_emcy, (unsigned long long)r.produced_status,
                  (unsigned long long)r.produced_emcy);
    counters_line = buf;
    bool counters_ok = r.status_differing == 0 && r.emcy_differing == 0;
    if (r.recorded_fault_emcy != c.faults) {
      std::snprintf(buf, sizeof buf,
                    "  faults differ: the recording has %llu fault EMCY, resim %llu faults\n",
                    (unsigned long long)r.recorded_fault_emcy, (unsigned long long)c.faults);
      counters_line += buf;
      counters_ok = false;
    }
    if (!live.is_null()) {
      CounterLine live_counters;
      bool same_live = true;
      for (const char* k : kResimCounters) {
        const uint64_t v = live[k];
        live_counters.add(resim_label(k), v);
        same_live = same_live && v == counter_value(c, k);
      }
      std::snprintf(buf, sizeof buf, "  live joint (%s):%s: %s\n", a.joint_stats.c_str(),
                    live_counters.c_str(), same_live ? "the same" : "DIFFERENT from resim's");
      counters_line += buf;
      counters_ok = counters_ok && same_live;
    }
    if (r.identical() && counters_ok) {
      std::printf(
          "joint %d (%s, %s): identical: %llu COMMAND frames recorded, %llu re-simulated, "
          "0 differences\n%s",
          j, a.bench.situation.c_str(), a.bench.controller.c_str(),
          static_cast<unsigned long long>(r.recorded), static_cast<unsigned long long>(r.produced),
          counters_line.c_str());
      continue;
    }
    all_same = false;
    std::printf(
        "joint %d (%s, %s): DIFFERENT: %llu of %llu COMMAND frames differ (recorded %llu, "
        "re-simulated %llu); first at cycle %lld (line %d); max |dtau| %.5f Nm; %llu STATUS and "
        "%llu EMCY differ; %llu driver actions no lock-step driver could take\n%s%s",
        j, a.bench.situation.c_str(), a.bench.controller.c_str(),
        static_cast<unsigned long long>(r.differing),
        static_cast<unsigned long long>(std::max(r.recorded, r.produced)),
        static_cast<unsigned long long>(r.recorded), static_cast<unsigned long long>(r.produced),
        static_cast<long long>(r.first_diff_cycle), r.first_diff_line, r.max_abs_dtau_nm,
        static_cast<unsigned long long>(r.status_differing),
        static_cast<unsigned long long>(r.emcy_differing),
        static_cast<unsigned long long>(r.driver_anomalies), r.listing.c_str(),
        counters_line.c_str());
  }
  return all_same ? 0 : 1;
}

int run_synth(const SynthArgs& a) {
  sim::BenchConfig bench;
  const sim::Situation* sit = nullptr;
  control::ControllerKind kind;
  if (!load("synth", a.bench, &bench, &sit, &kind)) return 2;
  if (std::llround(a.duration_s / bench.period_s) == 0) {  // no cycle: an empty trace
    std::fprintf(stderr,
                 "mrm-trace synth: --duration %g s: shorter than one control period (%g s)\n",
                 a.duration_s, bench.period_s);
    return 2;
  }
  SynthSpec spec;
  spec.bench = &bench;
  spec.situation = sit;
  spec.controller = kind;
  spec.seed = a.bench.seed;
  spec.duration_s = a.duration_s;
  spec.late_sensor_cycles = a.late_sensor_cycles;
  spec.end = a.end == "exit"           ? SynthEnd::kExit
             : a.end == "sync-timeout" ? SynthEnd::kSyncTimeout
                                       : SynthEnd::kNone;
  std::string error;
  if (!synth_trace(spec, a.out, &error)) {
    std::fprintf(stderr, "mrm-trace synth: %s\n", error.c_str());
    return 2;
  }
  return 0;
}

}  // namespace mrm::trace
