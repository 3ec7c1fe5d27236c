// SPDX-License-Identifier: Apache-2.0
// mrm-trace export: a candump trace as an MCAP file (trace/mcap_export.h).
#include <cstdio>
#include <memory>

#include "arm_config/arm_loader.h"
#include "firmware/control/joint_controller.h"

#include "tools/mrm_trace/commands.h"
#include "trace/mcap_export.h"
#include "trace/trace_input.h"

namespace mrm::trace {

int run_export(const ExportArgs& a) {
  dbc::ParseResult db;
  if (!a.no_dbc) {
    db = dbc::parse_file(a.dbc);
    if (!db.ok()) {
      std::fprintf(stderr, "mrm-trace export: %s:%d: %s\n", a.dbc.c_str(), db.error->line,
                   db.error->message.c_str());
      return 2;
    }
  }
  std::unique_ptr<ShadowJoints> shadow;
  arm::ArmConfig arm;
  if (!a.bench.situation.empty()) {
    std::string err;
    const arm::Situation* sit =
        config::load_arm_situation(a.bench.config, a.bench.situation, &arm, &err);
    control::ControllerKind kind;
    if (!sit) {
      std::fprintf(stderr, "mrm-trace export: %s\n", err.c_str());
      return 2;
    }
    if (!control::parse_controller_kind(a.bench.controller.c_str(), &kind)) {
      std::fprintf(stderr,
                   "mrm-trace export: --controller %s: expected adrc, baseline-sgn or "
                   "baseline-sat\n",
                   a.bench.controller.c_str());
      return 2;
    }
    shadow = std::make_unique<ShadowJoints>(arm, *sit, kind);
  }
  std::string text, error;
  if (!read_input(a.file, &text, &error)) {
    std::fprintf(stderr, "mrm-trace export: %s\n", error.c_str());
    return 2;
  }
  const std::string name = a.file == "-" ? "<stdin>" : a.file;
  const McapExportResult r =
      export_mcap(text, a.mcap, a.no_dbc ? nullptr : &db.db, name, shadow.get());
  if (!r.ok) {
    if (r.error_line > 0) {
      std::fprintf(stderr, "mrm-trace export: %s:%d: %s (nothing written)\n", name.c_str(),
                   r.error_line, r.error.c_str());
    } else if (r.output_error) {
      std::fprintf(stderr, "mrm-trace export: %s\n", r.error.c_str());  // names the file
    } else {
      std::fprintf(stderr, "mrm-trace export: %s: %s\n", name.c_str(), r.error.c_str());
    }
    return 2;
  }
  std::printf("%s: %zu frames, %llu decoded, %llu messages", a.mcap.c_str(), r.walk.frames,
              static_cast<unsigned long long>(r.decoded),
              static_cast<unsigned long long>(r.messages));
  if (shadow) {
    std::printf(", %llu shadow (%llu in step)", static_cast<unsigned long long>(r.shadow),
                static_cast<unsigned long long>(r.shadow_in_step));
  }
  for (const auto& [why, n] : r.refused) {
    std::printf("; refused (%s): %llu", why.c_str(), static_cast<unsigned long long>(n));
  }
  std::printf("\n");
  return 0;
}

}  // namespace mrm::trace
