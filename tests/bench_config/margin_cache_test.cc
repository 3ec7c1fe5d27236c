// SPDX-License-Identifier: Apache-2.0
// The family-margin cache (bench_config/margin_cache.h): a result from memory
// or from disk is the analysis's own, bit for bit; a change of any one input
// (a gain, the period, the family range, the law) misses; a damaged file is a
// miss and is written again; MRM_MARGIN_CACHE_DIR=off writes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "bench_config/margin_cache.h"
#include "tests/support/shipped_bench.h"
#include "tests/support/temp_dir.h"

namespace mrm::config {
namespace {

namespace fs = std::filesystem;
using analysis::FamilyRange;
using analysis::LawVariant;

// Loaded without the margin check, which would fill the cache.
control::JointControlParams shipped_gains() {
  sim::BenchConfig bench;
  std::string error;
  LoadOptions no_margins;
  no_margins.family_margins = false;
  EXPECT_TRUE(load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &bench, &error, no_margins))
      << error;
  return test::ShippedJoint1(bench).control;
}

class MarginCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(test::TempDir()) / ("margin_cache_test." + std::to_string(getpid()));
    fs::remove_all(dir_);
    setenv("MRM_MARGIN_CACHE_DIR", dir_.c_str(), 1);
    p_ = shipped_gains();
    clear_margin_cache_memory();
  }
  void TearDown() override {
    unsetenv("MRM_MARGIN_CACHE_DIR");
    fs::remove_all(dir_);
  }
  size_t files() const {
    if (!fs::exists(dir_)) return 0;
    size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += e.is_regular_file();
    return n;
  }
  fs::path dir_;
  control::JointControlParams p_;
};

bool same_bits(const analysis::WorstCase& a, const analysis::WorstCase& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST_F(MarginCache, MemoryThenDiskGiveTheAnalysisBitForBit) {
  const analysis::WorstCase direct = analysis::worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  const analysis::WorstCase first = cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_TRUE(same_bits(direct, first));
  EXPECT_EQ(margin_cache_stats().computed, 1);
  EXPECT_EQ(files(), 1u);
  EXPECT_TRUE(fs::exists(dir_ / margin_cache_key(p_, FamilyRange{}, LawVariant::kFirmware)));
  const analysis::WorstCase again = cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_TRUE(same_bits(direct, again));
  EXPECT_EQ(margin_cache_stats().memory_hits, 1);
  clear_margin_cache_memory();  // as a new process would
  const analysis::WorstCase disk = cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_TRUE(same_bits(direct, disk));
  EXPECT_EQ(margin_cache_stats().disk_hits, 1);
  EXPECT_EQ(margin_cache_stats().computed, 0);
}

TEST_F(MarginCache, ChangingOneInputMisses) {
  const std::string base = margin_cache_key(p_, FamilyRange{}, LawVariant::kFirmware);
  control::JointControlParams gain = p_;
  gain.eso_omega0_rad_s *= 1.0 + 1e-12;  // one gain, by a rounding step
  control::JointControlParams period = p_;
  period.period_s *= 2.0;
  control::JointControlParams friction = p_;
  friction.fs_hat_nm *= 1.01;  // moves the grid's friction slopes
  FamilyRange wider;
  wider.max_inertia_ratio = 100.0;  // 61 would be the same grid (ratios step by 1.25x): a hit
  EXPECT_NE(margin_cache_key(gain, FamilyRange{}, LawVariant::kFirmware), base);
  EXPECT_NE(margin_cache_key(period, FamilyRange{}, LawVariant::kFirmware), base);
  EXPECT_NE(margin_cache_key(friction, FamilyRange{}, LawVariant::kFirmware), base);
  EXPECT_NE(margin_cache_key(p_, wider, LawVariant::kFirmware), base);
  EXPECT_NE(margin_cache_key(p_, FamilyRange{}, LawVariant::kWholeTorqueFeedback), base);
  EXPECT_EQ(margin_cache_key(p_, FamilyRange{}, LawVariant::kFirmware), base);  // deterministic

  // Through the cache: the stored set hits, the changed gain is computed anew.
  cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  clear_margin_cache_memory();
  cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_EQ(margin_cache_stats().disk_hits, 1);
  const analysis::WorstCase changed = cached_worst_case(gain, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_EQ(margin_cache_stats().computed, 1);
  EXPECT_TRUE(same_bits(changed, analysis::worst_case(gain, FamilyRange{}, LawVariant::kFirmware)));
  EXPECT_EQ(files(), 2u);
}

TEST_F(MarginCache, DamagedFileIsAMissAndIsRewritten) {
  const analysis::WorstCase direct = cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  const fs::path f = dir_ / margin_cache_key(p_, FamilyRange{}, LawVariant::kFirmware);
  for (const char* damage : {"", "mrm-margin-cache 1 8 00ff", "not a cache file at all"}) {
    std::ofstream(f) << damage;
    clear_margin_cache_memory();
    EXPECT_TRUE(same_bits(direct, cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware)))
        << "'" << damage << "'";
    EXPECT_EQ(margin_cache_stats().computed, 1) << "'" << damage << "'";
  }
  clear_margin_cache_memory();
  cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_EQ(margin_cache_stats().disk_hits, 1);  // rewritten whole
}

TEST_F(MarginCache, OffKeepsItInMemoryOnly) {
  setenv("MRM_MARGIN_CACHE_DIR", "off", 1);
  cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  cached_worst_case(p_, FamilyRange{}, LawVariant::kFirmware);
  EXPECT_EQ(margin_cache_stats().computed, 1);
  EXPECT_EQ(margin_cache_stats().memory_hits, 1);
  EXPECT_EQ(files(), 0u);
}

}  // namespace
}  // namespace mrm::config
