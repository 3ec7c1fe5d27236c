// SPDX-License-Identifier: Apache-2.0
// mrm_candump against the syntax can-utils writes (lib.c sprint_canframe,
// candump.c log mode) and the malformed lines a truncated or hand-edited log has.
#include "candump/candump.h"

#include "tests/support/temp_path.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <utility>

namespace mrm::candump {
namespace {

Entry parse_ok(const std::string& line) {
  Entry e;
  Error err;
  EXPECT_EQ(parse_line(line, 7, &e, &err), LineStatus::kFrame) << line << ": " << err.message;
  return e;
}

Error parse_bad(const std::string& line) {
  Entry e;
  Error err;
  EXPECT_EQ(parse_line(line, 42, &e, &err), LineStatus::kError) << line;
  EXPECT_EQ(err.line, 42);
  return err;
}

TEST(Candump, ClassicStandardId) {
  const Entry e = parse_ok("(1436509052.249713) vcan0 123#DEADBEEF");
  EXPECT_EQ(e.sec, 1436509052);
  EXPECT_EQ(e.frac, 249713u);
  EXPECT_EQ(e.frac_digits, 6);
  EXPECT_EQ(e.timestamp_ns(), 1436509052249713000LL);
  EXPECT_EQ(e.iface, "vcan0");
  EXPECT_EQ(e.frame.id, 0x123u);
  EXPECT_EQ(e.frame.flags, 0);
  ASSERT_EQ(e.frame.len, 4);
  EXPECT_EQ(e.frame.data[0], 0xDE);
  EXPECT_EQ(e.frame.data[3], 0xEF);
  EXPECT_EQ(e.line, 7);
  EXPECT_EQ(e.direction, 0);
}

TEST(Candump, NineDecimalsAndLowerCaseHex) {
  const Entry e = parse_ok("(0000000001.000000002) can1 1abcdef0#00ff");
  EXPECT_EQ(e.frac_digits, 9);
  EXPECT_EQ(e.timestamp_ns(), 1000000002LL);
  EXPECT_EQ(e.frame.id, 0x1ABCDEF0u);
  EXPECT_EQ(e.frame.flags, CanFrame::kFlagExtended);
  ASSERT_EQ(e.frame.len, 2);
  EXPECT_EQ(e.frame.data[1], 0xFF);
}

TEST(Candump, RunsOfSpacesTabsCrlfAndDirection) {
  const Entry e = parse_ok("(1.000001)   vcan0\t  080#01000000  R\r\n");
  EXPECT_EQ(e.iface, "vcan0");
  EXPECT_EQ(e.frame.id, 0x80u);
  EXPECT_EQ(e.frame.len, 4);
  EXPECT_EQ(e.direction, 'R');
}

TEST(Candump, EmptyDataAndDotSeparators) {
  EXPECT_EQ(parse_ok("(1.000001) vcan0 7FF#").frame.len, 0);
  const Entry e = parse_ok("(1.000001) vcan0 001#11.22.33");
  ASSERT_EQ(e.frame.len, 3);
  EXPECT_EQ(e.frame.data[2], 0x33);
}

TEST(Candump, RemoteFrames) {
  Entry e = parse_ok("(1.000001) vcan0 123#R");
  EXPECT_EQ(e.frame.flags, CanFrame::kFlagRemote);
  EXPECT_EQ(e.frame.len, 0);
  e = parse_ok("(1.000001) vcan0 123#R7");
  EXPECT_EQ(e.frame.len, 7);
  e = parse_ok("(1.000001) vcan0 12345678#r8_C");
  EXPECT_EQ(e.frame.flags, CanFrame::kFlagRemote | CanFrame::kFlagExtended);
  EXPECT_EQ(e.len8_dlc, 0xC);
  EXPECT_EQ(format_frame(e.frame, 0, e.len8_dlc), "12345678#R8_C");
}

TEST(Candump, CanFdFlagsNibbleAcceptsAnyHexDigit) {
  const Entry e = parse_ok("(1.000001) vcan0 123##5" + std::string(24, 'A'));
  EXPECT_EQ(e.frame.flags, CanFrame::kFlagFd | CanFrame::kFlagBrs);
  EXPECT_EQ(e.fd_flags, 5);
  EXPECT_EQ(e.frame.len, 12);
  EXPECT_EQ(parse_ok("(1.000001) vcan0 123##F").fd_flags, 0xF);
  EXPECT_EQ(parse_ok("(1.000001) vcan0 123##0" + std::string(128, '0')).frame.len, 64);
}

TEST(Candump, ErrorFrame) {
  const Entry e = parse_ok("(1.000001) vcan0 20000004#0004000000000000");
  EXPECT_EQ(e.frame.flags, CanFrame::kFlagError);
  EXPECT_EQ(e.frame.id, 0x4u);  // CAN_ERR_CRTL, flag stripped as hal/ delivers it
  EXPECT_EQ(e.frame.len, 8);
  EXPECT_EQ(e.frame.data[1], 0x04);
  EXPECT_EQ(format_frame(e.frame), "20000004#0004000000000000");
}

TEST(Candump, Len8Dlc) {
  const Entry e = parse_ok("(1.000001) vcan0 123#1122334455667788_9");
  EXPECT_EQ(e.frame.len, 8);
  EXPECT_EQ(e.len8_dlc, 9);
  EXPECT_EQ(format_frame(e.frame, 0, e.len8_dlc), "123#1122334455667788_9");
}

TEST(Candump, SkippedLines) {
  Entry e;
  Error err;
  for (const char* l : {"", "   ", "\r", "# a comment", "DROPCOUNT: dropped 3 CAN frames"}) {
    EXPECT_EQ(parse_line(l, 1, &e, &err), LineStatus::kSkipped) << l;
  }
}

// Each line is refused with a message that names the problem (the part given).
template <size_t N>
void ExpectEachRefusedFor(const std::pair<const char*, const char*> (&lines)[N]) {
  for (const auto& [line, problem] : lines) {
    EXPECT_NE(parse_bad(line).message.find(problem), std::string::npos) << line;
  }
}

TEST(Candump, MalformedLinesNameTheProblem) {
  const std::pair<const char*, const char*> kLines[] = {
      {"vcan0 123#11", "'('"},
      {"(1.000001", "')'"},
      {"(1.0001) vcan0 123#11", "decimals"},
      {"(1x.000001) vcan0 123#11", "timestamp"},
      {"(1.000001)vcan0 123#11", "space"},
      {"(1.000001) vcan0 123#11 X", "'X'"},
      {"(1.000001) vcan0 123#11 R junk", "unexpected"},
  };
  ExpectEachRefusedFor(kLines);
}

TEST(Candump, TruncatedLines) {
  const std::pair<const char*, const char*> kLines[] = {
      {"(1.000001)", "truncated"},
      {"(1.000001) vcan0", "truncated"},
      {"(1.000001) vcan0 123#1", "truncated byte"},
      {"(1.000001) vcan0 123", "'#'"},
      {"(1.000001) vcan0 123##", "nibble"},
  };
  ExpectEachRefusedFor(kLines);
}

// Found by tests/fuzz (fuzz_candump): seconds whose nanoseconds overflow
// int64 were accepted and timestamp_ns() overflowed (UBSan).
TEST(Candump, TimestampBeyondInt64NanosecondsIsRefused) {
  const Error err = parse_bad("(1436509509052.000000) vcan0 123#11");
  EXPECT_NE(err.message.find("beyond 9223372035 s"), std::string::npos) << err.message;
  const Entry last = parse_ok("(9223372035.999999999) vcan0 123#11");
  EXPECT_EQ(last.timestamp_ns(), 9223372035999999999LL);
  parse_bad("(9223372036.000000) vcan0 123#11");
}

TEST(Candump, BadHex) {
  EXPECT_NE(parse_bad("(1.000001) vcan0 12G#11").message.find("bad hex"), std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 123#1G").message.find("'G'"), std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 123##X11").message.find("'X'"), std::string::npos);
}

TEST(Candump, WrongLengthForTheId) {
  EXPECT_NE(parse_bad("(1.000001) vcan0 12#11").message.find("2 hex digits"), std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 1234#11").message.find("4 hex digits"), std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 800#11").message.find("7FF"), std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 40000000#11").message.find("1FFFFFFF"), std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 123#112233445566778899").message.find("8 bytes"),
            std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 123##0" + std::string(18, '1')).message.find("9 bytes"),
            std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 20000004#0004").message.find("CAN_ERR_DLC"),
            std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 123#R9").message.find("0-8"), std::string::npos);
  EXPECT_NE(parse_bad("(1.000001) vcan0 123#11_9").message.find("8 data bytes"), std::string::npos);
}

TEST(Candump, FormatRoundTripsCanUtilsLines) {
  for (const std::string line : {
           "(1436509052.249713) vcan0 123#DEADBEEF",
           "(0000000001.000000002) can1 1ABCDEF0#00FF",
           "(0000000000.000001) vcan0 7FF#",
           "(0000000000.000001) vcan0 123#R7",
           "(0000000000.000001) vcan0 123##4112233",
           "(0000000000.000001) vcan0 20000040#0000000000000000",
           "(0000000000.000001) vcan0 080#01000000 T",
       }) {
    const Entry e = parse_ok(line);
    EXPECT_EQ(format_line(e), line);
  }
}

TEST(Candump, FormatPadsSecondsAndKeepsDecimals) {
  Entry e;
  e.sec = 5;
  e.frac = 42;
  e.iface = "vcan0";
  e.frame.id = 0x181;
  e.frame.len = 1;
  e.frame.data[0] = 0xA;
  EXPECT_EQ(format_line(e), "(0000000005.000042) vcan0 181#0A");
  e.frac_digits = 9;
  EXPECT_EQ(format_line(e), "(0000000005.000000042) vcan0 181#0A");
}

TEST(Candump, ParseWholeLogCollectsErrorsWithLineNumbers) {
  const ParseResult r = parse(
      "(1.000001) vcan0 080#00000000\n"
      "\n"
      "(1.000002) vcan0 181#zz\n"
      "DROPCOUNT: dropped 1 CAN frame\n"
      "(1.000003) vcan0 201#0000000000\n"
      "(1.0000");
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.entries.size(), 2u);
  EXPECT_EQ(r.entries[1].line, 5);
  EXPECT_EQ(r.skipped, 2u);
  ASSERT_EQ(r.errors.size(), 2u);
  EXPECT_EQ(r.errors[0].line, 3);
  EXPECT_EQ(r.errors[1].line, 6);
}

TEST(Candump, MaxErrorsBoundsTheList) {
  std::string text;
  for (int i = 0; i < 10; ++i) text += "junk\n";
  EXPECT_EQ(parse(text, 3).errors.size(), 3u);
}

TEST(Candump, ParseFile) {
  const std::string path = mrm::test::TempPath("candump_test", ".log");
  {
    std::ofstream f(path);
    f << "(1.000001) vcan0 123#11\n(1.000002) vcan0 124#22\n";
  }
  const ParseResult r = parse_file(path);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.entries.size(), 2u);
  std::remove(path.c_str());
  const ParseResult missing = parse_file(path);
  ASSERT_EQ(missing.errors.size(), 1u);
  EXPECT_EQ(missing.errors[0].line, 0);
}

TEST(Candump, ParseFrameAloneForCansendSyntax) {
  CanFrame f;
  std::string why;
  ASSERT_TRUE(parse_frame("202#0102030405", &f, nullptr, nullptr, &why)) << why;
  EXPECT_EQ(f.id, 0x202u);
  EXPECT_EQ(f.len, 5);
  CanFrame untouched;
  untouched.id = 99;
  EXPECT_FALSE(parse_frame("202#01020", &untouched, nullptr, nullptr, &why));
  EXPECT_EQ(untouched.id, 99u);
}

TEST(Candump, ValidFdLengths) {
  for (size_t n = 0; n <= 64; ++n) {
    const bool expect =
        n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
    EXPECT_EQ(valid_fd_len(n), expect) << n;
  }
}

}  // namespace
}  // namespace mrm::candump
