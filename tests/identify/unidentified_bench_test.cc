// SPDX-License-Identifier: Apache-2.0
// An unidentified bench (tools/commission, step 1): the joints' estimates
// deleted, what the module declares of itself (an elastic sensor's
// stiffness) kept in its controller section. The identification's loader
// takes it with the estimates' defaults and the declaration intact; the
// ordinary loader refuses it, naming the missing estimate.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>

#include "bench_config/bench_loader.h"
#include "tests/support/temp_path.h"

namespace mrm {
namespace {

std::string unidentified(const std::string& src) {
  YAML::Node b = YAML::LoadFile(src);
  const std::string dir = src.substr(0, src.rfind('/') + 1);
  for (const char* k : {"conditions_file", "situations_file"})
    b["bench"][k] = dir + b["bench"][k].as<std::string>();
  for (YAML::Node j : b["joints"]) {
    for (const char* k : {"bf_hat_nms_per_rad", "fc_hat_nm", "fs_hat_nm", "ftau_hat_s2_per_rad2"})
      j["controller"].remove(k);
  }
  const std::string path = test::TempPath("unidentified", ".yaml");
  std::ofstream(path) << YAML::Dump(b) << "\n";
  return path;
}

TEST(UnidentifiedBench, KeepsWhatTheModuleDeclares) {
  const std::string path = unidentified(MRM_SOURCE_DIR "/config/family/j2_spring.yaml");
  sim::BenchConfig b;
  std::string error;
  config::LoadOptions lo;
  lo.family_margins = false;
  lo.estimates_optional = true;
  ASSERT_TRUE(config::load_bench(path, &b, &error, lo)) << error;
  EXPECT_EQ(b.control.begin()->second[0].torque_sensor_stiffness_nm_per_rad, 1.0e4);
  EXPECT_FALSE(config::load_bench(path, &b, &error));
  EXPECT_NE(error.find("bf_hat_nms_per_rad"), std::string::npos) << error;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mrm
