// SPDX-License-Identifier: Apache-2.0
// mrm-trace inject's plan (trace/inject_plan.h): what it accepts,
// what it refuses and where, and the frames it derives.
#include "trace/inject_plan.h"

#include <gtest/gtest.h>

namespace mrm::trace {
namespace {

TEST(InjectPlan, ReadsLiteralReplayAndBadCrcLines) {
  std::vector<Injection> p;
  std::string err;
  ASSERT_TRUE(
      parse_inject_plan("# comment\n\n1500 len 181#0011223344\n"
                        "1530 crc badcrc:181\r\n1530\tstale   replay:202\n",
                        &p, &err))
      << err;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].sync, 1500u);
  EXPECT_EQ(p[0].name, "len");
  EXPECT_EQ(p[0].kind, Injection::Kind::kLiteral);
  EXPECT_EQ(p[0].frame.id, 0x181u);
  EXPECT_EQ(p[0].frame.len, 5);
  EXPECT_EQ(p[0].line, 3);
  EXPECT_EQ(p[1].kind, Injection::Kind::kBadCrc);
  EXPECT_EQ(p[1].source, 0x181u);
  EXPECT_EQ(p[2].kind, Injection::Kind::kReplay);
  EXPECT_EQ(p[2].source, 0x202u);
  EXPECT_EQ(p[2].line, 5);
}

TEST(InjectPlan, BadLinesNameTheLineAndTheFault) {
  struct Case {
    const char* text;
    const char* says;
  };
  const Case cases[] = {
      {"10 a 123#00\n5 b 123#00\n", "2: SYNC 5 goes back"},
      {"x a 123#00\n", "1: SYNC 'x' is not a counter"},
      {"-1 a 123#00\n", "1: SYNC '-1'"},
      {"1 a\n", "1: expected 'SYNC NAME FRAME'"},
      {"1 a 123#00 extra\n", "1: expected 'SYNC NAME FRAME'"},
      {"1 a/b 123#00\n", "1: NAME 'a/b'"},
      {"1 a junk:181\n", "1: 'junk:' is not replay: or badcrc:"},
      {"1 a replay:XYZ\n", "1: 'XYZ' is not a CAN id"},
      {"1 a replay:\n", "1: '' is not a CAN id"},
      {"1 a 123#0\n", "1: frame '123#0'"},
  };
  for (const Case& c : cases) {
    std::vector<Injection> p;
    std::string err;
    EXPECT_FALSE(parse_inject_plan(c.text, &p, &err)) << c.text;
    EXPECT_NE(err.find(c.says), std::string::npos) << c.text << " -> " << err;
  }
}

TEST(InjectPlan, DerivedFrames) {
  std::vector<Injection> p;
  std::string err;
  ASSERT_TRUE(parse_inject_plan("1 r replay:181\n1 c badcrc:181\n1 l 123#AB\n", &p, &err)) << err;
  CanFrame seen;
  seen.id = 0x181;
  seen.len = 3;
  seen.data[0] = 1;
  seen.data[1] = 2;
  seen.data[2] = 0x5A;
  CanFrame out;
  ASSERT_TRUE(injection_frame(p[0], &seen, &out));
  EXPECT_EQ(out.id, 0x181u);
  EXPECT_EQ(out.data[2], 0x5A);
  ASSERT_TRUE(injection_frame(p[1], &seen, &out));
  EXPECT_EQ(out.data[1], 2);
  EXPECT_EQ(out.data[2], 0x5A ^ 0xFF);                 // the CRC byte, inverted
  EXPECT_FALSE(injection_frame(p[0], nullptr, &out));  // nothing seen yet
  CanFrame empty;
  empty.id = 0x181;
  EXPECT_FALSE(injection_frame(p[1], &empty, &out));  // no byte to corrupt
  ASSERT_TRUE(injection_frame(p[2], nullptr, &out));
  EXPECT_EQ(out.id, 0x123u);
  EXPECT_EQ(out.data[0], 0xAB);
}

}  // namespace
}  // namespace mrm::trace
