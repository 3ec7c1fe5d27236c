// SPDX-License-Identifier: Apache-2.0
#include "lab/bus_compare.h"

#include <fstream>

#include "bench_config/bench_loader.h"

namespace mrm::lab {

long first_difference(const std::string& a, const std::string& b) {
  std::ifstream fa(a), fb(b);
  if (!fa || !fb) return -1;
  std::string la, lb;
  for (long n = 1;; ++n) {
    const bool ga = static_cast<bool>(std::getline(fa, la));
    const bool gb = static_cast<bool>(std::getline(fb, lb));
    if (!ga && !gb) return 0;
    if (ga != gb || la != lb) return n;
  }
}

void compare_with_in_process(const BusRunSpec& spec, const BusRunFiles& files,
                             sim::RunResult* result) {
  sim::BenchConfig bench;
  std::string cfg_error;
  const sim::Situation* sit =
      config::load_bench_situation(spec.config_path, spec.situation, &bench, &cfg_error);
  control::ControllerKind kind;
  if (!sit || !control::parse_controller_kind(spec.controller.c_str(), &kind)) {
    result->warnings.push_back("no in-process reference: " + cfg_error);
  } else {
    sim::RunSpec ref;
    ref.bench = &bench;
    ref.situation = sit;
    ref.controller = kind;
    ref.seed = spec.seed ? spec.seed : sit->seed;
    ref.duration_s = spec.duration_s;
    ref.csv_path = files.work + "/inproc.csv";
    const sim::RunResult r = sim::run_lockstep(ref);
    const long line =
        r.ok ? first_difference(ref.csv_path, spec.out_dir + "/" + files.tag + ".csv") : -1;
    if (line != 0) {
      std::string w = line < 0 ? "cannot compare with the in-process run"
                               : "DIFFERS from the in-process run from cycle " +
                                     std::to_string(line - 2) + " on (CSV line " +
                                     std::to_string(line) + ")";
      if (files.record) {
        w += "; replay each joint: mrm-trace resim " + files.bus_logs.front() + " --config " +
             spec.config_path + " --situation " + spec.situation + " --controller " +
             spec.controller + " --joint N";
      }
      result->warnings.push_back(w);
    }
  }
}

}  // namespace mrm::lab
