// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_lab/identify_cmd.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "bench_config/bench_loader.h"
#include "cli/table_options.h"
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
  size_t rows = 0;
  const auto* table = module::identification_param_table(&rows);
  cli::add_table_options(c, table, rows, &o->limits, "", module::kIdentificationFlags);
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
  return master::print_identification_outcome(r, o.limits, spec.trace_path, "mrm-lab identify");
}

}  // namespace mrm::lab
