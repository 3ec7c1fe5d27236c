// SPDX-License-Identifier: Apache-2.0
// A config file with a missing, unknown or out-of-range key fails to load with
// a message that names the file and the key; nothing runs half-configured.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <regex>
#include <sstream>
#include <string>

#include "bench_config/bench_loader.h"

namespace mrm {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Copies config/ to a temp dir, applies an edit to one file, loads the bench
// (into *out when given).
std::string load_with(const std::string& file, const std::string& from, const std::string& to,
                      sim::BenchConfig* out = nullptr) {
  // One folder per test and process: ctest runs the cases in parallel.
  const fs::path dir =
      fs::path(::testing::TempDir()) /
      ("cfg_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
       std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* f : {"bench_2joint.yaml", "conditions.yaml", "situations.yaml"}) {
    fs::copy_file(fs::path(MRM_SOURCE_DIR) / "config" / f, dir / f,
                  fs::copy_options::overwrite_existing);
  }
  std::string text = slurp(dir / file);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test edit not found: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  std::ofstream(dir / file) << text;
  sim::BenchConfig b;
  std::string error;
  const bool ok = config::load_bench((dir / "bench_2joint.yaml").string(), out ? out : &b, &error);
  return ok ? "" : error;
}

// Each part stands in the message, and the message is shown when one does not.
void ExpectMentions(const std::string& message, std::initializer_list<const char*> parts) {
  for (const char* part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << part << " not in: " << message;
}

TEST(ConfigErrors, TheShippedFilesLoad) {
  sim::BenchConfig b;
  std::string error;
  EXPECT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &b, &error)) << error;
  EXPECT_EQ(b.situations.size(), 3u);
  EXPECT_EQ(b.control.size(), 3u);
}

TEST(ConfigErrors, MissingKeyNamesFileAndKey) {
  const std::string e = load_with("bench_2joint.yaml", "    link_com_m: 0.14\n", "");
  ExpectMentions(e, {"bench_2joint.yaml", "link_com_m", "joints[0]"});
}

TEST(ConfigErrors, UnknownKeyNamesFileAndKey) {
  const std::string e = load_with("conditions.yaml", "  rho_f_nm: 3.0e-3\n",
                                  "  rho_f_nm: 3.0e-3\n  rho_typo_nm: 1\n");
  ExpectMentions(e, {"conditions.yaml", "rho_typo_nm"});
}

TEST(ConfigErrors, OutOfRangeNamesKeyRangeAndUnit) {
  const std::string e = load_with("bench_2joint.yaml", "link_mass_kg: 2.0", "link_mass_kg: -2.0");
  ExpectMentions(e, {"joints[0].link_mass_kg", "out of range", "kg"});
}

TEST(ConfigErrors, MissingControllerParameterNamesItsUnit) {
  const std::string e = load_with("conditions.yaml", "  eso_omega0_rad_s: 400.0", "");
  ExpectMentions(e, {"eso_omega0_rad_s", "rad/s"});
}

TEST(ConfigErrors, DisturbanceAboveTable2BoundIsRejected) {
  const std::string e = load_with("situations.yaml", "{start_s: 20, end_s: 28, amplitude_nm: 0.3",
                                  "{start_s: 20, end_s: 28, amplitude_nm: 0.9");
  ExpectMentions(e, {"situations.delighting.handshakes[0].amplitude_nm"});
}

// "[a*]pi[/b]": each part is a whole finite number. An empty factor once read
// as 0 (and read freed memory, as AddressSanitizer found).
TEST(ConfigErrors, PiExpressionsAreReadWholeOrRejected) {
  sim::BenchConfig b;
  EXPECT_EQ(load_with("situations.yaml", "amplitude_rad: pi/18", "amplitude_rad: 2*pi/36", &b), "");
  EXPECT_DOUBLE_EQ(b.situations.at("delighting").trajectories[0][1].amplitude_rad, M_PI / 18);
  for (const char* bad : {"*pi/18", "x*pi/18", "inf*pi", "pi/", "pi/0", "pi/18x", "2*pi*2"}) {
    const std::string e = load_with("situations.yaml", "amplitude_rad: pi/18",
                                    std::string("amplitude_rad: '") + bad + "'");
    EXPECT_NE(e.find("cannot read '" + std::string(bad) + "' as a number"), std::string::npos)
        << bad << ": " << e;
    ExpectMentions(e, {"situations.yaml"});
  }
}

TEST(ConfigErrors, CrossCheckObserverBandwidthAgainstSampleRate) {
  const std::string e =
      load_with("conditions.yaml", "eso_omega0_rad_s: 400.0", "eso_omega0_rad_s: 1200.0");
  ExpectMentions(e, {"eso_omega0_rad_s * period_s"});
}

// Design for the family: a gain set that the loop analysis shows unstable for
// some arm the module can be built into is refused, with where it fails.
TEST(ConfigErrors, GainsUnstableOnSomeArmOfTheFamilyAreRejected) {
  const std::string e =
      load_with("conditions.yaml", "torque_fb_direct_share: 0.7", "torque_fb_direct_share: 1.0");
  ExpectMentions(e, {"conditions.yaml", "on an arm this module can be part of", "x Im gamma^2"});
}

// And the second refusal: every mode decays but one is damped less than
// 0.05 on some arm (direct share 0.85: 0.027).
TEST(ConfigErrors, GainsTooLightlyDampedOnSomeArmOfTheFamilyAreRejected) {
  const std::string e =
      load_with("conditions.yaml", "torque_fb_direct_share: 0.7", "torque_fb_direct_share: 0.85");
  ExpectMentions(e, {"conditions.yaml", "too lightly damped", "< 0.05", "x Im gamma^2"});
}

TEST(ConfigErrors, SyntaxErrorGivesLine) {
  const std::string e = load_with("situations.yaml", "situations:", "situations: [");
  ExpectMentions(e, {"situations.yaml", "line"});
}

TEST(ConfigErrors, MissingFileIsNamed) {
  sim::BenchConfig b;
  std::string error;
  EXPECT_FALSE(config::load_bench("/nonexistent/bench.yaml", &b, &error));
  ExpectMentions(error, {"/nonexistent/bench.yaml"});
}

// joints[].axis: parallel | perpendicular (default parallel); joint 1 has no
// previous axis to be perpendicular to.
TEST(ConfigErrors, BadAxisNamesKeyAndChoices) {
  const std::string e = load_with("bench_2joint.yaml", "  - axis: parallel\n    link_mass_kg: 1.2",
                                  "  - axis: diagonal\n    link_mass_kg: 1.2");
  EXPECT_NE(e.find("bench_2joint.yaml: joints[1].axis: 'diagonal' is not one of parallel, "
                   "perpendicular"),
            std::string::npos)
      << e;
}

// An enum setting is one of its choices by name; an older file's index (0, 1)
// still loads; anything else names the key, the choices and the line.
TEST(ConfigErrors, EnumSettingNamesItsChoices) {
  const std::string e =
      load_with("bench_2joint.yaml", "fallback_mode: zero_torque", "fallback_mode: dampng");
  ExpectMentions(
      e, {"safety.fallback_mode", "'dampng' is not one of zero_torque, damping", "line 21"});
  EXPECT_EQ(load_with("bench_2joint.yaml", "fallback_mode: zero_torque", "fallback_mode: 1"), "");
  EXPECT_NE(load_with("bench_2joint.yaml", "fallback_mode: zero_torque", "fallback_mode: 2")
                .find("'2' is not one of"),
            std::string::npos);
  const std::string v = load_with("conditions.yaml", "velocity_source: filtered_difference",
                                  "velocity_source: [eso_x2]");
  ExpectMentions(v, {"velocity_source", "expected one of filtered_difference, eso_x2"});
}

TEST(ConfigErrors, FirstJointCannotBePerpendicular) {
  const std::string e =
      load_with("bench_2joint.yaml", "  - axis: parallel ", "  - axis: perpendicular ");
  EXPECT_NE(e.find("bench_2joint.yaml: joints[0].axis: joint 1 turns about the base's horizontal"),
            std::string::npos)
      << e;
}

TEST(ConfigErrors, AxisIsOptionalAndRead) {
  sim::BenchConfig b;
  std::string error;
  ASSERT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &b, &error)) << error;
  EXPECT_EQ(b.plant.joints[1].axis, sim::JointAxis::kParallel);
  const std::string second = "  - axis: parallel\n    link_mass_kg: 1.2";
  EXPECT_EQ(load_with("bench_2joint.yaml", second, "  - link_mass_kg: 1.2", &b), "");
  EXPECT_EQ(b.plant.joints[1].axis, sim::JointAxis::kParallel);
  EXPECT_EQ(
      load_with("bench_2joint.yaml", second, "  - axis: perpendicular\n    link_mass_kg: 1.2", &b),
      "");
  EXPECT_EQ(b.plant.joints[1].axis, sim::JointAxis::kPerpendicular);
}

// plant.integrator: rk4 | rosenbrock2 (optional, default rk4), with either sensor.
TEST(ConfigErrors, IntegratorIsOptionalReadAndChecked) {
  sim::BenchConfig b;
  const std::string line = "  integrator: rosenbrock2 ";
  EXPECT_EQ(load_with("bench_2joint.yaml", line, "  # no integrator ", &b), "");
  EXPECT_EQ(b.plant.integrator, sim::PlantParams::Integrator::kRk4);
  EXPECT_EQ(load_with("bench_2joint.yaml", line, "  integrator: rk4 ", &b), "");
  EXPECT_EQ(b.plant.integrator, sim::PlantParams::Integrator::kRk4);
  EXPECT_EQ(load_with("bench_2joint.yaml", "", "", &b), "");
  EXPECT_EQ(b.plant.integrator, sim::PlantParams::Integrator::kRosenbrock2);
  std::string e = load_with("bench_2joint.yaml", line, "  integrator: euler ");
  EXPECT_NE(e.find("bench_2joint.yaml: plant.integrator: 'euler' is not one of rk4, rosenbrock2"),
            std::string::npos)
      << e;
  // Either sensor takes either integrator (the spring's ROS2 is implicit in the spring).
  EXPECT_EQ(load_with("bench_2joint.yaml", "sensor_model: rigid ", "sensor_model: spring ", &b),
            "");
  EXPECT_EQ(b.plant.integrator, sim::PlantParams::Integrator::kRosenbrock2);
  EXPECT_EQ(b.plant.sensor_model, sim::SensorModel::kSpring);
}

}  // namespace
}  // namespace mrm
