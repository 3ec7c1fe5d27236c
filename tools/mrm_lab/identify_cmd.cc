// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_lab/identify_cmd.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "bench_config/bench_loader.h"
#include "lab/identify_run.h"

namespace mrm::lab {

constexpr const char* kAbout =
    "Identification run in-process: each joint module enters its identification mode "
    "(constant-velocity sweeps both ways at log-spaced velocities, then a multi-sine per "
    "joint and posture) inside the limits given; writes DIR/identification.log (candump) "
    "for `mrm-trace identify`.";

CLI::App* add_identify_command(CLI::App* app, IdentifyOptions* o) {
  CLI::App* c = app->add_subcommand("identify", kAbout);
  c->add_option("--config", o->config, "bench file (YAML)")->required()->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "output directory")->capture_default_str();
  c->add_option("--span", o->limits.span_rad,
                "position limit: |q - q0| in rad around each joint's starting angle")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--velocity-max", o->limits.velocity_max_rad_s, "velocity limit, rad/s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--torque-max", o->limits.torque_max_nm, "motor torque limit, Nm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--seed", o->seed, "seed of the simulated sensors")->capture_default_str();
  c->add_flag("--quiet", o->quiet, "no progress display");
  return c;
}

int run_identify(const IdentifyOptions& o) {
  sim::BenchConfig bench;
  std::string error;
  config::LoadOptions lo;
  lo.estimates_optional = true;  // identification needs none of them
  if (!config::load_bench(o.config, &bench, &error, lo)) {
    std::fprintf(stderr, "mrm-lab identify: %s\n", error.c_str());
    return 2;
  }
  const std::string bad = check_identification_limits(bench, o.limits);
  if (!bad.empty()) {
    std::fprintf(stderr, "mrm-lab identify: %s\n", bad.c_str());
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  IdentifyRunSpec spec;
  spec.bench = &bench;
  spec.limits = o.limits;
  spec.seed = o.seed;
  spec.trace_path = (std::filesystem::path(o.out) / "identification.log").string();
  if (!o.quiet) {
    spec.progress = [](double t, double d, int identifying) {
      std::fprintf(stderr, "\ridentify: %6.1f / %.1f s, %d joint(s) identifying", t, d,
                   identifying);
    };
  }
  const IdentifyRunResult r = run_identification(spec);
  if (!o.quiet) std::fputc('\n', stderr);
  if (!r.ok) {
    std::fprintf(stderr, "mrm-lab identify: %s\n", r.error.c_str());
    return 2;
  }
  int status = 0;
  for (size_t i = 0; i < r.joints.size(); ++i) {
    const JointOutcome& j = r.joints[i];
    if (!j.entered) {
      std::fprintf(stderr, "mrm-lab identify: joint %zu refused the identification mode\n", i + 1);
      status = 1;
    } else if (j.fault != FaultCode::kNone) {
      std::fprintf(stderr,
                   "mrm-lab identify: joint %zu left its limits at t = %.3f s (%s; span %g rad, "
                   "velocity %g rad/s): it went to its safe state\n",
                   i + 1, j.fault_t, to_string(j.fault), o.limits.span_rad,
                   o.limits.velocity_max_rad_s);
      status = 1;
    }
    std::printf("joint %zu: q - q0 in [%+.3f, %+.3f] rad, |tau| <= %.4f Nm%s\n", i + 1, j.q_min,
                j.q_max, j.tau_max, j.fault != FaultCode::kNone ? ", FAULT" : "");
  }
  std::printf("trace: %s (%.1f s)\n", spec.trace_path.c_str(), r.duration_s);
  return status;
}

}  // namespace mrm::lab
