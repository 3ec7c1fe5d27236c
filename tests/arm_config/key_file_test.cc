// SPDX-License-Identifier: Apache-2.0
// The key file of an authenticated bus (arm_config/key_file.h): each bad
// case refused with the file and what is wrong, and no message ever holds
// a key.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "arm_config/key_file.h"

namespace mrm::arm {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMaster = "000102030405060708090a0b0c0d0e0f";
constexpr const char* kJoint1 = "2b7e151628aed2a6abf7158809cf4f3c";
constexpr const char* kOther = "ffeeddccbbaa99887766554433221100";

class KeyFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("keys_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text, unsigned mode = 0600) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    ::chmod(p.c_str(), mode);
    return p;
  }
  std::string Error(const std::string& path) {
    KeyRecord k;
    std::string e;
    EXPECT_FALSE(load_key_file(path, &k, &e));
    for (const char* key : {kMaster, kJoint1, kOther}) {
      EXPECT_EQ(e.find(key), std::string::npos) << "a key in the message: " << e;
    }
    EXPECT_NE(e.find(path), std::string::npos) << e;
    return e;
  }
  fs::path dir_;
};

TEST_F(KeyFileTest, LoadsAJointsKeys) {
  const std::string p =
      Write("j1.key", std::string("# joint 1\n0 ") + kMaster + "\n\n1 " + kJoint1 + "  # own\n");
  KeyRecord k;
  std::string e;
  ASSERT_TRUE(load_key_file(p, &k, &e)) << e;
  auth::Keys keys;
  ASSERT_TRUE(joint_keys(k, p, 1, &keys, &e)) << e;
  EXPECT_EQ(keys.master[15], 0x0f);
  EXPECT_EQ(keys.node[0], 0x2b);
  EXPECT_FALSE(joint_keys(k, p, 2, &keys, &e));
  EXPECT_NE(e.find("no key for node 2"), std::string::npos) << e;
}

TEST_F(KeyFileTest, Missing) {
  EXPECT_NE(Error((dir_ / "none.key").string()).find("missing"), std::string::npos);
}

TEST_F(KeyFileTest, ReadableByOthers) {
  const std::string e = Error(Write("j1.key", std::string("1 ") + kJoint1 + "\n", 0644));
  EXPECT_NE(e.find("permissions 0644"), std::string::npos) << e;
  EXPECT_NE(e.find("owner-only"), std::string::npos) << e;
  EXPECT_NE(Error(Write("g.key", std::string("1 ") + kJoint1 + "\n", 0640)).find("0640"),
            std::string::npos);
}

TEST_F(KeyFileTest, WrongLengthOrFormat) {
  std::string e = Error(Write("short.key", std::string("1 ") + std::string(kJoint1, 30) + "\n"));
  EXPECT_NE(e.find("line 1: the key of node 1 is 30 characters, not 32 hex digits"),
            std::string::npos)
      << e;
  std::string bad = kJoint1;
  bad[5] = 'g';
  e = Error(Write("hex.key", "1 " + bad + "\n"));
  EXPECT_NE(e.find("not hex digits"), std::string::npos) << e;
  e = Error(Write("node.key", std::string("64 ") + kJoint1 + "\n"));
  EXPECT_NE(e.find("node '64' is not 0..63"), std::string::npos) << e;
  e = Error(Write("twice.key", std::string("1 ") + kJoint1 + "\n1 " + kOther + "\n"));
  EXPECT_NE(e.find("line 2: node 1 has a key already"), std::string::npos) << e;
  e = Error(Write("empty.key", "# nothing\n"));
  EXPECT_NE(e.find("holds no key"), std::string::npos) << e;
}

TEST_F(KeyFileTest, AJointKeyThatDiffersFromTheMastersRecord) {
  const std::string rec =
      Write("master.key", std::string("0 ") + kMaster + "\n1 " + kJoint1 + "\n");
  const std::string j1 = Write("j1.key", std::string("0 ") + kMaster + "\n1 " + kOther + "\n");
  KeyRecord r, j;
  std::string e;
  ASSERT_TRUE(load_key_file(rec, &r, &e)) << e;
  ASSERT_TRUE(load_key_file(j1, &j, &e)) << e;
  EXPECT_TRUE(matches_record(r, rec, r, rec, 1, &e)) << e;
  ASSERT_FALSE(matches_record(j, j1, r, rec, 1, &e));
  EXPECT_NE(
      e.find("key file " + j1 + ": the key of node 1 differs from the master's record in " + rec),
      std::string::npos)
      << e;
  EXPECT_EQ(e.find(kOther), std::string::npos) << e;
}

}  // namespace
}  // namespace mrm::arm
