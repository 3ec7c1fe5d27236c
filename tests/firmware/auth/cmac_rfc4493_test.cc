// SPDX-License-Identifier: Apache-2.0
// AES-128-CMAC against the four examples of RFC 4493, section 4 (key
// 2b7e1516..., messages of 0, 16, 40 and 64 bytes).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/auth/cmac.h"

namespace {

using mrm::auth::Cmac;
using mrm::auth::kKeyBytes;
using mrm::auth::kMacBytes;

std::vector<uint8_t> hex(const std::string& s) {
  std::vector<uint8_t> out;
  for (size_t i = 0; i + 1 < s.size(); i += 2)
    out.push_back(std::stoi(s.substr(i, 2), nullptr, 16));
  return out;
}

constexpr const char* kKey = "2b7e151628aed2a6abf7158809cf4f3c";
constexpr const char* kMessage =
    "6bc1bee22e409f96e93d7e117393172aae2d8a571e03ac9c9eb76fac45af8e51"
    "30c81c46a35ce411e5fbc1191a0a52eff69f2445df4f9b17ad2b417be66c3710";

struct Example {
  size_t len;
  const char* tag;
};
constexpr Example kExamples[] = {
    {0, "bb1d6929e95937287fa37d129b756746"},
    {16, "070a16b46b4d4144f79bdd9dd04a287c"},
    {40, "dfa66747de9ae63030ca32611497c827"},
    {64, "51f0bebf7e3b9d92fc49741779363cfe"},
};

TEST(Rfc4493, FourExamples) {
  Cmac c;
  uint8_t key[kKeyBytes];
  const std::vector<uint8_t> k = hex(kKey);
  for (size_t i = 0; i < kKeyBytes; ++i) key[i] = k[i];
  ASSERT_TRUE(c.set_key(key));
  const std::vector<uint8_t> msg = hex(kMessage);
  // Twice over: the second pass checks the context is reused with its key.
  for (int pass = 0; pass < 2; ++pass) {
    for (const Example& e : kExamples) {
      uint8_t tag[kMacBytes];
      ASSERT_TRUE(c.hrt_mac(msg.data(), e.len, tag));
      EXPECT_EQ(std::vector<uint8_t>(tag, tag + kMacBytes), hex(e.tag)) << "Mlen " << e.len;
    }
  }
}

TEST(Rfc4493, NoKeyNoTag) {
  Cmac c;
  uint8_t tag[kMacBytes];
  EXPECT_FALSE(c.has_key());
  EXPECT_FALSE(c.hrt_mac(nullptr, 0, tag));
}

}  // namespace
