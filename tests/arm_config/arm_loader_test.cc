// SPDX-License-Identifier: Apache-2.0
// The arm's loader (what mrm-joint and mrm-master run) reads the same arm as
// the bench's loader from every shipped file, refuses what it owns, and skips
// exactly the keys that the bench reads.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "arm_config/arm_loader.h"
#include "bench_config/bench_loader.h"
#include "sim_bus/plant_params.h"

namespace mrm {
namespace {

namespace fs = std::filesystem;

const fs::path kConfig = fs::path(MRM_SOURCE_DIR) / "config";

template <typename T>
std::set<std::string> names(const control::ParamInfo<T>* (*table_of)(size_t*) noexcept) {
  size_t n = 0;
  const control::ParamInfo<T>* t = table_of(&n);
  std::set<std::string> out;
  for (size_t i = 0; i < n; ++i) out.insert(t[i].name);
  return out;
}

// Every declared row equal (memcmp would compare the structs' padding too).
template <typename T>
void expect_same_rows(const control::ParamInfo<T>* (*table_of)(size_t*) noexcept, const T& a,
                      const T& b) {
  size_t n = 0;
  const control::ParamInfo<T>* t = table_of(&n);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(t[i].get(a), t[i].get(b)) << t[i].name;
}

void expect_same_arm(const arm::ArmConfig& a, const arm::ArmConfig& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.period_s, b.period_s);
  EXPECT_EQ(a.lockstep_timeout_s, b.lockstep_timeout_s);
  expect_same_rows(module::safety_param_table, a.safety, b.safety);
  EXPECT_EQ(a.bus.format, b.bus.format);
  EXPECT_EQ(a.bus.bitrate_bps, b.bus.bitrate_bps);
  EXPECT_EQ(a.bus.buses.size(), b.bus.buses.size());
  ASSERT_EQ(a.n(), b.n());
  for (int i = 0; i < a.n(); ++i) {
    EXPECT_EQ(a.joints[i].trajectory_of_joint, b.joints[i].trajectory_of_joint);
    EXPECT_EQ(a.joints[i].trajectory_scale, b.joints[i].trajectory_scale);
  }
  ASSERT_EQ(a.control.size(), b.control.size());
  for (const auto& [name, joints] : a.control) {
    ASSERT_EQ(joints.size(), b.control.at(name).size());
    for (size_t i = 0; i < joints.size(); ++i) {
      SCOPED_TRACE(name + " joint " + std::to_string(i + 1));
      expect_same_rows(control::joint_control_param_table, joints[i], b.control.at(name)[i]);
    }
  }
  ASSERT_EQ(a.situations.size(), b.situations.size());
  for (const auto& [name, s] : a.situations) {
    const arm::Situation& t = b.situations.at(name);
    EXPECT_EQ(s.condition, t.condition);
    EXPECT_EQ(s.duration_s, t.duration_s);
    EXPECT_EQ(s.seed, t.seed);
    ASSERT_EQ(s.trajectories.size(), t.trajectories.size());
  }
}

TEST(ArmLoader, ReadsTheSameArmAsTheBenchFromEveryShippedFile) {
  int files = 0;
  for (const fs::path& dir : {kConfig, kConfig / "family"}) {
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string f = e.path().filename().string();
      if (e.path().extension() != ".yaml" || f == "conditions.yaml" || f == "situations.yaml" ||
          f == "family.yaml" || f.rfind("conditions", 0) == 0 || f.rfind("situations", 0) == 0)
        continue;
      sim::BenchConfig bench;
      arm::ArmConfig arm;
      std::string error;
      if (!config::load_bench(e.path().string(), &bench, &error)) continue;  // not a bench file
      ASSERT_TRUE(config::load_arm(e.path().string(), &arm, &error)) << f << ": " << error;
      SCOPED_TRACE(f);
      expect_same_arm(arm, bench);
      ++files;
    }
  }
  EXPECT_GE(files, 3);
}

// Loads bench_2joint.yaml with `from` replaced by `to` through the arm's
// loader; returns its error ("" when it loads) and the arm in *out if given.
std::string load_arm_edited(const std::string& from, const std::string& to,
                            arm::ArmConfig* out = nullptr) {
  const fs::path dir =
      fs::path(::testing::TempDir()) /
      ("arm_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
       std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* f : {"conditions.yaml", "situations.yaml"}) {
    fs::copy_file(kConfig / f, dir / f, fs::copy_options::overwrite_existing);
  }
  std::ifstream in(kConfig / "bench_2joint.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const size_t at = text.find(from);
  if (at == std::string::npos) return "test: '" + from + "' is not in bench_2joint.yaml";
  text.replace(at, from.size(), to);
  std::ofstream(dir / "bench_2joint.yaml") << text;
  arm::ArmConfig arm;
  std::string error;
  config::load_arm((dir / "bench_2joint.yaml").string(), &arm, &error);
  fs::remove_all(dir);
  if (out) *out = arm;
  return error;
}

// The optional `interaction` section sets every joint's monitor and yielding,
// joints[i].interaction that joint's over it; a bad entry names its key.
TEST(ArmLoader, ReadsTheInteractionSectionAndAJointsOwn) {
  arm::ArmConfig arm;
  ASSERT_EQ("", load_arm_edited("safety:", "interaction:\n  gap_s: 1.5\nsafety:", &arm));
  ASSERT_EQ(arm.joints.size(), 2u);
  EXPECT_EQ(arm.joints[0].interaction.gap_s, 1.5);
  EXPECT_EQ(arm.joints[1].interaction.gap_s, 1.5);
  EXPECT_EQ(arm.joints[0].interaction.yield_enable, 0.0) << "yielding off by default";
  ASSERT_EQ("",
            load_arm_edited("trajectory_of_joint: 2",
                            "trajectory_of_joint: 2\n    interaction: {yield_enable: 1}", &arm));
  EXPECT_EQ(arm.joints[0].interaction.yield_enable, 0.0);
  EXPECT_EQ(arm.joints[1].interaction.yield_enable, 1.0);
  const arm::Situation& sit = arm.situations.begin()->second;
  EXPECT_EQ(arm::joint_module_config(arm, sit, 1, control::ControllerKind::kAdrc)
                .interaction.yield_enable,
            1.0);
  EXPECT_NE(load_arm_edited("safety:", "interaction:\n  yield_enable: 0.5\nsafety:")
                .find("interaction.yield_enable"),
            std::string::npos);
  EXPECT_NE(load_arm_edited("safety:", "interaction:\n  gap_sec: 1\nsafety:").find("gap_sec"),
            std::string::npos);
  EXPECT_NE(load_arm_edited("safety:", "interaction:\n  tap_max_s: 2\nsafety:")
                .find("interaction.tap_max_s"),
            std::string::npos)
      << "a tap longer than the gap that ends an episode";
}

// A per-joint key that neither the arm nor the bench reads is an error in the
// arm's loader too: the deployed programs do not run a misspelt file.
TEST(ArmLoader, RefusesAnUnknownJointKey) {
  const std::string e = load_arm_edited("link_mass_kg: 2.0", "link_mas_kg: 2.0");
  EXPECT_NE(e.find("joints[0].link_mas_kg: unknown key"), std::string::npos) << e;
}

TEST(ArmLoader, RefusesAFractionalIndex) {
  const std::string e = load_arm_edited("trajectory_of_joint: 2", "trajectory_of_joint: 1.5");
  EXPECT_NE(e.find("joints[1].trajectory_of_joint: expected a whole number"), std::string::npos)
      << e;
}

// yaml-cpp would keep a repeated key's first value: the loader refuses the
// file, naming it and both lines.
TEST(ArmLoader, RefusesADuplicateKey) {
  const std::string e =
      load_arm_edited("link_mass_kg: 2.0", "link_mass_kg: 2.0\n    link_mass_kg: 3.0");
  EXPECT_NE(e.find("bench_2joint.yaml: line "), std::string::npos) << e;
  EXPECT_NE(e.find(": duplicate key 'link_mass_kg' (first at line "), std::string::npos) << e;
}

TEST(ArmLoader, LoadsTheUneditedFile) { EXPECT_EQ("", load_arm_edited("name:", "name:")); }

// The names the arm's loader skips are the ones the bench's tables declare:
// a plant key added to sim_bus without this list would make mrm-joint refuse
// every bench file, and one left here after it went would hide a typo.
TEST(ArmLoader, SkipsExactlyTheBenchesJointKeys) {
  std::set<std::string> bench = names(sim::joint_plant_param_table);
  bench.insert("axis");
  bench.insert("true_friction");
  const std::vector<std::string>& listed = config::bench_only_keys().joint;
  EXPECT_EQ(bench, std::set<std::string>(listed.begin(), listed.end()));
  // The module's rotor and gear are the arm's (the controller's table).
  const std::set<std::string> control = names(control::joint_control_param_table);
  EXPECT_TRUE(control.count("rotor_inertia_kgm2") && control.count("gear_ratio"));
  for (const std::string& k : listed) EXPECT_FALSE(control.count(k)) << k;
}

}  // namespace
}  // namespace mrm
