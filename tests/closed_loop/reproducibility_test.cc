// SPDX-License-Identifier: Apache-2.0
// Runs are bit-for-bit reproducible with the same seed, and the seed matters.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "bench_config/bench_loader.h"
#include "sim_bus/lockstep_runner.h"
#include "tests/support/temp_path.h"

namespace mrm {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string run_to_csv(const sim::BenchConfig& b, uint64_t seed, const std::string& tag) {
  sim::RunSpec spec;
  spec.bench = &b;
  spec.situation = &b.situations.at("fusion");
  spec.controller = control::ControllerKind::kAdrc;
  spec.seed = seed;
  spec.duration_s = 22.0;  // includes the first beats at 20 s
  spec.csv_path = mrm::test::TempPath("repro_" + tag, ".csv");
  const sim::RunResult r = sim::run_lockstep(spec);
  EXPECT_TRUE(r.ok) << r.error;
  return slurp(spec.csv_path);
}

TEST(Reproducibility, SameSeedSameBitsOtherSeedOtherBits) {
  sim::BenchConfig b;
  std::string error;
  ASSERT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &b, &error)) << error;
  const std::string a = run_to_csv(b, 7, "a");
  const std::string again = run_to_csv(b, 7, "b");
  const std::string other = run_to_csv(b, 8, "c");
  ASSERT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == again) << "two runs with seed 7 differ";
  EXPECT_FALSE(a == other) << "seed 8 gave the same time series as seed 7";
}

}  // namespace
}  // namespace mrm
