// SPDX-License-Identifier: Apache-2.0
// mrm-mcu-vectors: writes the golden traces as the Cortex-M7 replay image's
// table (firmware/mcu/README.md), after replaying every joint of every trace
// through the firmware on the host with the same code the image runs
// (firmware/mcu/replay.cc): a trace the host does not reproduce bit for bit,
// or one the simple replay driver cannot drive, is refused.
//   mrm-mcu-vectors --out vectors.cc --run sadness:adrc:tests/data/sadness_adrc.log ...
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench_config/bench_loader.h"
#include "cli/args.h"
#include "cli/parse.h"
#include "firmware/control/joint_params_check.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/wire_format.h"
#include "sim_bus/lockstep_runner.h"
#include "tools/mrm_mcu_vectors/write_vectors.h"
#include "trace/trace_input.h"

namespace mrm::mcu_vectors {
namespace {

// SITUATION:CONTROLLER:PATH
bool parse_run(const std::string& text, std::string* sit, std::string* ctl, std::string* path) {
  const size_t a = text.find(':');
  const size_t b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos) return false;
  *sit = text.substr(0, a);
  *ctl = text.substr(a + 1, b - a - 1);
  *path = text.substr(b + 1);
  return !sit->empty() && !ctl->empty() && !path->empty();
}

// The joint's configuration as the image's plain tables.
void fill_config(const module::JointModuleConfig& c, JointVectors* v) {
  size_t n = 0;
  const auto* ct = control::joint_control_param_table(&n);
  for (size_t i = 0; i < n; ++i) v->control.push_back(ct[i].get(c.control));
  const auto* st = module::safety_param_table(&n);
  for (size_t i = 0; i < n; ++i) v->safety.push_back(st[i].get(c.safety));
  for (int i = 0; i < c.trajectory.size(); ++i) {
    const control::SineTerm& t = c.trajectory.term(i);
    v->trajectory.insert(v->trajectory.end(), {t.amplitude_rad, t.omega_rad_s, t.phase_rad});
  }
  v->config.node = c.node;
  v->config.kind = static_cast<uint8_t>(c.kind);
  v->config.auto_start = c.auto_start;
}

int run(int argc, char** argv) {
  CLI::App app{"The golden traces as the Cortex-M7 replay image's table (firmware/mcu)"};
  std::string config = MRM_DEFAULT_CONFIG, out;
  std::vector<std::string> runs;
  app.add_option("--config", config, "bench file the traces were made with")
      ->capture_default_str()
      ->check(mrm::cli::input_file(false));
  app.add_option("--out", out, "C++ source to write (via OUT.tmp)")
      ->required()
      ->check(mrm::cli::output_file());
  app.add_option("--run", runs, "SITUATION:CONTROLLER:TRACE, one per golden trace")->required();
  MRM_CLI_PARSE(app, argc, argv);

  std::vector<JointVectors> table;
  for (const std::string& spec : runs) {
    std::string sit_name, ctl_name, path, error, text;
    if (!parse_run(spec, &sit_name, &ctl_name, &path)) {
      std::fprintf(stderr, "mrm-mcu-vectors: --run %s: expected SITUATION:CONTROLLER:TRACE\n",
                   spec.c_str());
      return 2;
    }
    sim::BenchConfig bench;
    const sim::Situation* sit = config::load_bench_situation(config, sit_name, &bench, &error);
    if (!sit) {
      std::fprintf(stderr, "mrm-mcu-vectors: --run %s: %s\n", spec.c_str(), error.c_str());
      return 2;
    }
    control::ControllerKind kind;
    if (!control::parse_controller_kind(ctl_name.c_str(), &kind)) {
      std::fprintf(stderr,
                   "mrm-mcu-vectors: --run %s: controller '%s': expected adrc, baseline-sgn or "
                   "baseline-sat\n",
                   spec.c_str(), ctl_name.c_str());
      return 2;
    }
    if (!trace::read_input(path, &text, &error)) {
      std::fprintf(stderr, "mrm-mcu-vectors: %s\n", error.c_str());
      return 2;
    }
    const int joints = static_cast<int>(bench.joints.size());
    for (int j = 0; j < joints; ++j) {
      JointVectors v;
      v.trace = std::filesystem::path(path).filename().string();
      v.controller = ctl_name;
      const module::JointModuleConfig cfg = sim::joint_module_config(bench, *sit, j, kind);
      fill_config(cfg, &v);
      const uint8_t node = cfg.node;
      std::string bad;
      const trace::WalkResult w = trace::walk(text, [&](const candump::Entry& e, std::string_view) {
        const CanFrame& f = e.frame;
        const bool std_data = !(f.flags & (CanFrame::kFlagError | CanFrame::kFlagExtended |
                                           CanFrame::kFlagRemote | CanFrame::kFlagFd));
        const bool input = f.id == wire::kNmtId || f.id == wire::kSyncId || f.id == sensor_id(node);
        if (!input && f.id != command_id(node)) return;
        if (!std_data || f.len > 8) {
          if (bad.empty()) bad = "line " + std::to_string(e.line) + ": not a classic data frame";
          return;
        }
        append_frame(input ? &v.inputs : &v.commands, f.id, f.data, f.len);
      });
      if (!w.ok || !bad.empty()) {
        std::fprintf(stderr, "mrm-mcu-vectors: %s: %s\n", path.c_str(),
                     !w.ok
                         ? ("line " + std::to_string(w.error.line) + ": " + w.error.message).c_str()
                         : bad.c_str());
        return 2;
      }
      // The image's path: tables -> config -> replay. Must reproduce the recording here.
      const mcu::ReplayRun r = v.run();
      module::JointModuleConfig back;
      control::ParamCheck check;
      const mcu::ConfigError ce = mcu::make_config(r.config, &back, &check);
      if (ce != mcu::ConfigError::kNone) {
        std::fprintf(stderr, "mrm-mcu-vectors: %s joint %d: %s (%s = %g %s)\n", path.c_str(), j + 1,
                     mcu::to_string(ce), check.what, check.value, check.requirement);
        return 2;
      }
      const mcu::ReplayResult res = mcu::replay(r, back, -1, nullptr);
      if (!res.well_formed || res.differing != 0 || res.recorded == 0 || res.held_cycles != 0) {
        std::fprintf(stderr,
                     "mrm-mcu-vectors: %s joint %d (%s): the host replay does not reproduce the "
                     "recording (%u of %u COMMAND frames differ, first #%d; %u held cycles): "
                     "regenerate the trace (tests/data/regenerate.sh) or use mrm-trace resim, "
                     "whose driver model covers deadlines and timeouts\n",
                     path.c_str(), j + 1, ctl_name.c_str(), res.differing, res.recorded,
                     res.first_diff, res.held_cycles);
        return 1;
      }
      std::printf("%s joint %d (%s): %u input frames, %u COMMAND frames reproduced on the host\n",
                  v.trace.c_str(), j + 1, ctl_name.c_str(), res.inputs, res.produced);
      table.push_back(std::move(v));
    }
  }
  const std::string tmp = out + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << vectors_source(table, std::filesystem::path(config).filename().string() + " and " +
                                   std::to_string(runs.size()) + " traces");
    if (!f.good()) {
      std::fprintf(stderr, "mrm-mcu-vectors: cannot write %s\n", tmp.c_str());
      std::filesystem::remove(tmp);
      return 2;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    std::fprintf(stderr, "mrm-mcu-vectors: cannot rename %s to %s: %s\n", tmp.c_str(), out.c_str(),
                 ec.message().c_str());
    return 2;
  }
  return 0;
}

}  // namespace
}  // namespace mrm::mcu_vectors

int main(int argc, char** argv) { return mrm::mcu_vectors::run(argc, argv); }
