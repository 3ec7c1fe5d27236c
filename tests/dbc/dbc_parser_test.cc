// SPDX-License-Identifier: Apache-2.0
// The DBC parser on small inline databases: syntax, errors with line numbers,
// Intel/Motorola, signed/unsigned, multiplexing.
#include "dbc/dbc.h"

#include <gtest/gtest.h>

namespace mrm {
namespace dbc {
namespace {

constexpr const char* kDbc = R"(VERSION "test"

NS_ :
	CM_
	BA_DEF_
	VAL_

BS_:

BU_: A B

BO_ 291 MSG: 8 A
 SG_ LeU16 : 0|16@1+ (1,0) [0|65535] "" B
 SG_ LeS8 : 16|8@1- (0.5,-1) [-65|62.5] "Nm" B,A
 SG_ BeU16 : 31|16@0+ (1,0) [0|65535] "" B
 SG_ BeNib : 51|8@0- (1,0) [-128|127] "" B
 SG_ Bit : 63|1@1+ (1,0) [0|1] "" B

BO_ 2147483905 EXT: 2 B
 SG_ Sel M : 0|4@1+ (1,0) [0|15] "" A
 SG_ A0 m0 : 8|8@1+ (1,0) [0|255] "" A
 SG_ A1 m1 : 8|8@1- (1,0) [-128|127] "" A
 SG_ Always : 4|4@1+ (1,0) [0|15] "" A

CM_ "db comment";
CM_ BO_ 291 "a message
over two lines";
CM_ SG_ 291 LeS8 "signed";
BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;
BA_DEF_DEF_ "GenMsgCycleTime" 0;
BA_ "GenMsgCycleTime" BO_ 291 10;
VAL_ 2147483905 Sel 1 "one" 0 "zero" ;
SIG_VALTYPE_ 291 LeU16 : 0;
)";

TEST(DbcParser, ParsesMessagesSignalsAndExtras) {
  const ParseResult r = parse(kDbc);
  ASSERT_TRUE(r.ok()) << r.error->line << ": " << r.error->message;
  const Database& db = r.db;
  EXPECT_EQ(db.version, "test");
  EXPECT_EQ(db.nodes, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(db.comment, "db comment");
  ASSERT_EQ(db.messages.size(), 2u);
  const Message* m = db.message(291);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->name, "MSG");
  EXPECT_EQ(m->dlc, 8u);
  EXPECT_EQ(m->transmitter, "A");
  EXPECT_EQ(m->comment, "a message\nover two lines");
  EXPECT_EQ(m->cycle_time_ms(), 10u);
  const Signal* s = m->signal("LeS8");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->start_bit, 16u);
  EXPECT_EQ(s->length, 8u);
  EXPECT_TRUE(s->is_signed);
  EXPECT_EQ(s->byte_order, ByteOrder::kLittleEndian);
  EXPECT_EQ(s->factor, 0.5);
  EXPECT_EQ(s->offset, -1.0);
  EXPECT_EQ(s->minimum, -65.0);
  EXPECT_EQ(s->maximum, 62.5);
  EXPECT_EQ(s->unit, "Nm");
  EXPECT_EQ(s->receivers, (std::vector<std::string>{"B", "A"}));
  EXPECT_EQ(s->comment, "signed");
  EXPECT_EQ(m->signal("BeU16")->byte_order, ByteOrder::kBigEndian);

  const Message* e = db.message(257, true);
  ASSERT_NE(e, nullptr);
  EXPECT_TRUE(e->extended);
  EXPECT_EQ(db.message(257, false), nullptr);
  EXPECT_TRUE(e->signal("Sel")->is_multiplexer);
  EXPECT_EQ(e->signal("A1")->multiplexer_value, 1u);
  EXPECT_FALSE(e->signal("Always")->multiplexer_value.has_value());
  EXPECT_EQ(e->signal("Sel")->value_table.at(1), "one");
}

TEST(DbcDecode, IntelMotorolaSignedUnsigned) {
  const ParseResult r = parse(kDbc);
  ASSERT_TRUE(r.ok());
  const Message& m = *r.db.message(291);
  const uint8_t data[8] = {0x34, 0x12, 0xFE, 0xAB, 0xCD, 0x00, 0x5A, 0x80};
  const auto v = decode(m, data, 8);
  EXPECT_EQ(find(v, "LeU16")->raw, 0x1234);
  EXPECT_EQ(find(v, "LeS8")->raw, -2);
  EXPECT_EQ(find(v, "LeS8")->physical, -2.0);  // -2 * 0.5 - 1
  EXPECT_EQ(find(v, "BeU16")->raw, 0xABCD);    // MSB at byte 3 bit 7
  // Motorola start 51 = byte 6 bit 3: bits 3..0 of byte 6 (0xA), then bits 7..4 of byte 7 (0x8).
  EXPECT_EQ(find(v, "BeNib")->raw, static_cast<int8_t>(0xA8));
  EXPECT_EQ(find(v, "Bit")->raw, 1);
}

// 32-bit fields (the SYNC counter): unsigned raw values up to 2^32 - 1 come out
// exactly and are not sign-extended; signed ones are.
TEST(DbcDecode, ThirtyTwoBitSignalsAreExact) {
  const ParseResult r = parse(R"(BO_ 128 W: 8 A
 SG_ U32 : 0|32@1+ (1,0) [0|4294967295] "" B
 SG_ S32 : 32|32@1- (1,0) [-2147483648|2147483647] "" B
)");
  ASSERT_TRUE(r.ok()) << r.error->line << ": " << r.error->message;
  const Message& m = *r.db.message(128);
  EXPECT_EQ(m.signal("U32")->maximum, 4294967295.0);
  EXPECT_EQ(m.signal("S32")->minimum, -2147483648.0);
  const struct {
    uint32_t bits;
    int64_t u_raw, s_raw;
  } cases[] = {
      {0x00000000u, 0, 0},
      {0x00000001u, 1, 1},
      {0x7FFFFFFFu, 0x7FFFFFFF, 0x7FFFFFFF},
      {0x80000000u, 0x80000000LL, -0x80000000LL},
      {0x12345678u, 0x12345678, 0x12345678},
      {0xFFFFFFFEu, 0xFFFFFFFELL, -2},
      {0xFFFFFFFFu, 0xFFFFFFFFLL, -1},
  };
  for (const auto& c : cases) {
    uint8_t data[8];
    for (int i = 0; i < 4; ++i) {
      data[i] = data[4 + i] = static_cast<uint8_t>(c.bits >> (8 * i));
    }
    const auto v = decode(m, data, 8);
    ASSERT_NE(find(v, "U32"), nullptr);
    ASSERT_NE(find(v, "S32"), nullptr);
    EXPECT_EQ(find(v, "U32")->raw, c.u_raw) << c.bits;
    EXPECT_EQ(find(v, "U32")->physical, static_cast<double>(c.u_raw)) << c.bits;
    EXPECT_EQ(find(v, "S32")->raw, c.s_raw) << c.bits;
    EXPECT_EQ(find(v, "S32")->physical, static_cast<double>(c.s_raw)) << c.bits;
  }
  // A 32-bit signal needs all four bytes.
  const uint8_t three[3] = {1, 2, 3};
  EXPECT_EQ(find(decode(m, three, 3), "U32"), nullptr);
}

TEST(DbcDecode, MultiplexedSignalsFollowTheMultiplexer) {
  const ParseResult r = parse(kDbc);
  ASSERT_TRUE(r.ok());
  const Message& m = *r.db.message(257, true);
  const uint8_t page0[2] = {0x30, 0xFF};
  auto v = decode(m, page0, 2);
  EXPECT_EQ(find(v, "Sel")->raw, 0);
  EXPECT_EQ(find(v, "Always")->raw, 3);
  EXPECT_EQ(find(v, "A0")->raw, 255);
  EXPECT_EQ(find(v, "A1"), nullptr);
  const uint8_t page1[2] = {0x01, 0xFF};
  v = decode(m, page1, 2);
  EXPECT_EQ(find(v, "A0"), nullptr);
  EXPECT_EQ(find(v, "A1")->raw, -1);
  const uint8_t page2[2] = {0x02, 0xFF};
  v = decode(m, page2, 2);
  EXPECT_EQ(find(v, "A0"), nullptr);
  EXPECT_EQ(find(v, "A1"), nullptr);
  // Too short a frame: only what fits is decoded.
  v = decode(m, page0, 1);
  EXPECT_NE(find(v, "Sel"), nullptr);
  EXPECT_EQ(find(v, "A0"), nullptr);
}

void expect_error(const char* text, int line, const char* fragment) {
  const ParseResult r = parse(text);
  ASSERT_FALSE(r.ok()) << text;
  EXPECT_EQ(r.error->line, line) << r.error->message;
  EXPECT_NE(r.error->message.find(fragment), std::string::npos) << r.error->message;
}

TEST(DbcParser, ErrorsCarryLineNumbers) {
  expect_error("VERSION \"\"\n\nBO_ 1 X 8 A\n", 3, "':'");
  expect_error(
      "BO_ 1 X: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\n SG_ T : 0|8@2+ (1,0) [0|1] \"\" B\n", 3,
      "byte order");
  expect_error("BO_ 1 X: 1 A\n SG_ S : 4|8@1+ (1,0) [0|1] \"\" B\n", 2, "does not fit");
  expect_error("BO_ 1 X: 1 A\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\n\nVAL_ 1 T 0 \"a\" ;\n", 4,
               "no signal T");
  expect_error("CM_ BO_ 5 \"x\";\n", 1, "no message");
  expect_error("\n\nCM_ \"open\n", 3, "unterminated string");
  expect_error("BA_DEF_ BO_ \"X\" INT 0 1\n", 1, "';'");
  expect_error("BO_ 1 X: 1 A\n SG_ S m0 : 0|8@1+ (1,0) [0|1] \"\" B\n", 1, "no M");
  expect_error("BO_ 1 X: 1 A\nBO_ 1 Y: 1 A\n", 2, "duplicate");
  expect_error(" SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\n", 1, "outside");
}

TEST(DbcParser, MissingFile) {
  const ParseResult r = parse_file("/nonexistent/x.dbc");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error->line, 0);
}

}  // namespace
}  // namespace dbc
}  // namespace mrm
