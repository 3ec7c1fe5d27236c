// SPDX-License-Identifier: Apache-2.0
// The kept boot epoch (arm_config/epoch_file.h): a missing file is boot 1,
// each boot counts up durably, a corrupt file is refused and left as it is.
#include "arm_config/epoch_file.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

namespace mrm::arm {
namespace {

class EpochFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string t = testing::TempDir() + "/epoch_XXXXXX";
    ASSERT_NE(::mkdtemp(t.data()), nullptr);
    dir_ = t;
    path_ = dir_ + "/keys.epoch";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_, path_;
};

TEST_F(EpochFile, MissingIsBootOneThenEachBootCountsUp) {
  uint32_t e = 0;
  std::string note, error;
  ASSERT_TRUE(next_boot_epoch(path_, &e, &note, &error)) << error;
  EXPECT_EQ(e, 1u);
  EXPECT_NE(note.find("missing; this is boot 1"), std::string::npos) << note;
  ASSERT_TRUE(next_boot_epoch(path_, &e, &note, &error)) << error;
  EXPECT_EQ(e, 2u);
  EXPECT_TRUE(note.empty());
  uint32_t kept = 0;
  ASSERT_EQ(read_epoch(path_, &kept, &error), EpochRead::kOk);
  EXPECT_EQ(kept, 2u);
  EXPECT_FALSE(std::filesystem::exists(path_ + ".tmp"));
}

TEST_F(EpochFile, CorruptIsRefusedAndLeftAsItIs) {
  for (const char* text : {"garbage\n", "", "-3\n", "4294967296\n", "12 13\n"}) {
    { std::ofstream(path_) << text; }
    uint32_t e = 77;
    std::string note, error;
    EXPECT_FALSE(next_boot_epoch(path_, &e, &note, &error)) << text;
    EXPECT_EQ(e, 77u);
    EXPECT_NE(error.find("epoch file " + path_ + ": "), std::string::npos) << error;
    EXPECT_NE(error.find("is not a boot count"), std::string::npos) << error;
    std::ifstream in(path_);
    const std::string left((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(left, text);
  }
}

TEST_F(EpochFile, AnExhaustedCountIsRefused) {
  std::string error, note;
  ASSERT_TRUE(write_epoch(path_, 4294967295u, &error)) << error;
  uint32_t e = 0;
  EXPECT_FALSE(next_boot_epoch(path_, &e, &note, &error));
  EXPECT_NE(error.find("exhausted"), std::string::npos) << error;
}

TEST_F(EpochFile, AnUnwritableFolderIsAnError) {
  uint32_t e = 0;
  std::string note, error;
  EXPECT_FALSE(next_boot_epoch(dir_ + "/no/such/keys.epoch", &e, &note, &error));
  EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
}

}  // namespace
}  // namespace mrm::arm
