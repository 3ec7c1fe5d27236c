// SPDX-License-Identifier: Apache-2.0
// Every E2E-protected frame of the wire table (wire_table.h, e2e = true),
// found by iterating the table: valid frames are built from the table alone
// (each signal a random raw value in its range, the CRC over id and bytes),
// and the decoder must accept them and refuse every single-bit flip of the
// payload (kBadCrc), the bytes under any other id, every other length, and a
// receiver's alive check must refuse a repeated or stale counter. Deleting a
// decoder's CRC check, or leaving the id out of the CRC, fails these tests.
// Deterministic: a fixed seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "firmware/protocol/wire_table.h"

namespace mrm {
namespace {

using wire::Message;
using wire::Signal;

// What a receiver gets from a frame: the decoder's verdict and the alive
// counter it decoded.
struct Decoded {
  DecodeResult result = DecodeResult::kWrongId;
  int alive = -1;
};

// The decoder of a protected message, by the type its id classifies as. A
// protected message without a decoder here fails the test that meets it.
bool decode_protected(const CanFrame& f, const Message& m, uint8_t node, BusFormat fmt,
                      Decoded* out) {
  switch (classify(m.base_id + node).type) {
    case MessageType::kSensor: {
      SensorMsg s;
      out->result = decode_sensor(f, node, &s, fmt);
      out->alive = s.alive;
      return true;
    }
    case MessageType::kCommand: {
      CommandMsg c;
      out->result = decode_command(f, node, &c, fmt);
      out->alive = c.alive;
      return true;
    }
    case MessageType::kStatus: {
      StatusMsg st;
      out->result = decode_status(f, node, &st, fmt);
      out->alive = st.alive;
      return true;
    }
    case MessageType::kMotor: {
      MotorMsg mo;
      out->result = decode_motor(f, node, &mo, fmt);
      out->alive = mo.alive;
      return true;
    }
    case MessageType::kContact: {
      ContactMsg co;
      out->result = decode_contact(f, node, &co, fmt);
      out->alive = co.alive;
      return true;
    }
    default:
      return false;
  }
}

DecodeResult decode_or_fail(const CanFrame& f, const Message& m, uint8_t node, BusFormat fmt) {
  Decoded d;
  if (!decode_protected(f, m, node, fmt, &d)) {
    ADD_FAILURE() << m.name << " is E2E protected but this test knows no decoder for it";
  }
  return d.result;
}

const Signal* find_signal(const Message& m, const char* name) {
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    if (wire::same_name(m.signals[i].name, name)) return &m.signals[i];
  }
  return nullptr;
}

// Writes a raw value into the signal's bits (little endian, DBC @1 numbering).
void put_bits(uint8_t* d, const Signal& s, int64_t raw) {
  const uint64_t u = static_cast<uint64_t>(raw);
  for (uint8_t b = 0; b < s.bits; ++b) {
    const unsigned at = s.start_bit + b;
    const uint8_t bit = static_cast<uint8_t>(1u << (at % 8));
    if ((u >> b) & 1u) {
      d[at / 8] |= bit;
    } else {
      d[at / 8] &= static_cast<uint8_t>(~bit);
    }
  }
}

// The pages of a message: its multiplexer's range, or one page (-1) when it
// has none.
std::vector<int> pages_of(const Message& m) {
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    const Signal& s = m.signals[i];
    if (s.page == wire::kMultiplexer) {
      std::vector<int> p;
      for (int64_t v = s.min_raw; v <= s.max_raw; ++v) p.push_back(static_cast<int>(v));
      return p;
    }
  }
  return {wire::kEveryPage};
}

// A valid frame of message m for node, from the table alone: every signal of
// the page a random raw value in its range, the alive counter `alive`,
// unused bits zero, the CRC last over the id and the bytes before it.
CanFrame table_frame(const Message& m, uint8_t node, BusFormat fmt, int page, int alive,
                     std::mt19937* rng) {
  CanFrame f;
  f.id = m.base_id + node;
  f.len = wire::dlc_for(m, fmt);
  f.flags = fmt == BusFormat::kFd ? (CanFrame::kFlagFd | CanFrame::kFlagBrs) : 0;
  const Signal* crc = find_signal(m, "Crc");
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    const Signal& s = m.signals[i];
    if (&s == crc) continue;
    int64_t raw;
    if (s.page == wire::kMultiplexer) {
      raw = page;
    } else if (s.page != wire::kEveryPage && s.page != page) {
      continue;
    } else if (wire::same_name(s.name, "AliveCounter")) {
      raw = alive;
    } else {
      raw = std::uniform_int_distribution<int64_t>(s.min_raw, s.max_raw)(*rng);
    }
    put_bits(f.data, s, raw);
  }
  const uint8_t crc_byte = static_cast<uint8_t>(crc->start_bit / 8);
  f.data[crc_byte] = e2e_crc(f.id, f.data, crc_byte);
  return f;
}

std::vector<const Message*> protected_messages() {
  std::vector<const Message*> v;
  for (const Message& m : wire::kMessages) {
    if (m.e2e) v.push_back(&m);
  }
  return v;
}

constexpr uint8_t kNodes[] = {1, 3, 42, 63};
constexpr BusFormat kFormats[] = {BusFormat::kClassic, BusFormat::kFd};
constexpr int kFramesPerCase = 12;

// Runs body(m, node, fmt, frame, alive) on kFramesPerCase table frames of
// every protected message, node, format and page.
template <typename Body>
void for_each_frame(Body body) {
  std::mt19937 rng(0x2F2F);
  for (const Message* m : protected_messages()) {
    for (uint8_t node : kNodes) {
      for (BusFormat fmt : kFormats) {
        for (int page : pages_of(*m)) {
          for (int k = 0; k < kFramesPerCase; ++k) {
            const int alive = k % (wire::kAliveMax + 1);
            SCOPED_TRACE(std::string(m->name) + " node " + std::to_string(node) + " format " +
                         std::to_string(static_cast<int>(fmt)) + " page " + std::to_string(page) +
                         " frame " + std::to_string(k));
            body(*m, node, fmt, table_frame(*m, node, fmt, page, alive, &rng), alive);
          }
        }
      }
    }
  }
}

TEST(E2eFrames, TheTableProtectsSensorCommandAndStatusEachWithCrcAndAlive) {
  std::vector<std::string> names;
  for (const Message* m : protected_messages()) {
    names.push_back(m->name);
    const Signal* crc = find_signal(*m, "Crc");
    const Signal* alive = find_signal(*m, "AliveCounter");
    ASSERT_NE(crc, nullptr) << m->name;
    ASSERT_NE(alive, nullptr) << m->name;
    // The CRC is a whole byte, the last one of the classic frame: it covers
    // every byte before it.
    EXPECT_EQ(crc->start_bit % 8, 0) << m->name;
    EXPECT_EQ(crc->bits, 8) << m->name;
    EXPECT_EQ(crc->start_bit / 8 + 1, m->dlc) << m->name;
    EXPECT_EQ(alive->max_raw, wire::kAliveMax) << m->name;
  }
  // The frames the joint's safety rests on stay protected (a table edit that
  // drops the flag fails here, not silently in the loops below).
  for (const char* needed : {"SENSOR", "COMMAND", "STATUS"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), needed), names.end()) << needed;
  }
}

TEST(E2eFrames, AFrameBuiltFromTheTableIsAcceptedWithItsAliveCounter) {
  for_each_frame([](const Message& m, uint8_t node, BusFormat fmt, const CanFrame& f, int alive) {
    Decoded d;
    ASSERT_TRUE(decode_protected(f, m, node, fmt, &d)) << m.name << ": no decoder";
    ASSERT_EQ(d.result, DecodeResult::kOk) << to_string(d.result);
    EXPECT_EQ(d.alive, alive);
  });
}

TEST(E2eFrames, EverySingleBitFlipOfThePayloadFailsTheCrc) {
  for_each_frame([](const Message& m, uint8_t node, BusFormat fmt, const CanFrame& f, int) {
    for (unsigned bit = 0; bit < 8u * m.dlc; ++bit) {
      CanFrame g = f;
      g.data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
      const DecodeResult r = decode_or_fail(g, m, node, fmt);
      ASSERT_EQ(r, DecodeResult::kBadCrc) << "bit " << bit << ": " << to_string(r);
    }
  });
}

// The id is in the CRC (E2E data ID): the same bytes sent as another node's
// frame of the same message fail the CRC, and under any other 11-bit id at
// all the frame is refused.
TEST(E2eFrames, TheBytesUnderAnyOtherIdAreRefused) {
  for_each_frame([](const Message& m, uint8_t node, BusFormat fmt, const CanFrame& f, int) {
    for (uint8_t other = wire::kMinNode; other <= wire::kMaxNode; ++other) {
      if (other == node) continue;
      CanFrame g = f;
      g.id = m.base_id + other;
      const DecodeResult r = decode_or_fail(g, m, other, fmt);
      ASSERT_EQ(r, DecodeResult::kBadCrc) << "as node " << int(other) << ": " << to_string(r);
    }
    for (uint32_t id = 0; id <= wire::kMaxStandardId; ++id) {
      if (id == f.id) continue;
      CanFrame g = f;
      g.id = id;
      ASSERT_NE(decode_or_fail(g, m, node, fmt), DecodeResult::kOk) << "id " << id;
    }
  });
}

TEST(E2eFrames, EveryOtherLengthIsRefused) {
  for_each_frame([](const Message& m, uint8_t node, BusFormat fmt, const CanFrame& f, int) {
    for (unsigned len = 0; len <= sizeof(f.data); ++len) {
      if (len == f.len) continue;
      CanFrame g = f;
      g.len = static_cast<uint8_t>(len);
      const DecodeResult r = decode_or_fail(g, m, node, fmt);
      ASSERT_EQ(r, DecodeResult::kWrongLength) << "len " << len << ": " << to_string(r);
    }
  });
}

// The receiver's side of E2E: decoded frames through an alive check. A
// frame repeated (stuck sender, replay) and an old frame replayed later are
// refused; the sender's next frame is still accepted.
TEST(E2eFrames, ARepeatedOrStaleAliveCounterIsRefused) {
  std::mt19937 rng(0xA11E);
  for (const Message* m : protected_messages()) {
    for (BusFormat fmt : kFormats) {
      for (int page : pages_of(*m)) {
        SCOPED_TRACE(std::string(m->name) + " page " + std::to_string(page));
        const uint8_t node = 5;
        AliveCounterCheck check;
        std::vector<CanFrame> sent;
        auto receive = [&](const CanFrame& f) {
          Decoded d;
          EXPECT_TRUE(decode_protected(f, *m, node, fmt, &d));
          EXPECT_EQ(d.result, DecodeResult::kOk) << to_string(d.result);
          return check.check(static_cast<uint8_t>(d.alive));
        };
        for (int k = 0; k < 40; ++k) {
          sent.push_back(table_frame(*m, node, fmt, page, k % (wire::kAliveMax + 1), &rng));
          EXPECT_FALSE(refuses(receive(sent.back()))) << "frame " << k;
        }
        EXPECT_EQ(receive(sent.back()), AliveResult::kRepeated);
        for (int back = 1; back <= 12; ++back) {
          AliveCounterCheck again = check;
          const AliveResult r = receive(sent[sent.size() - 1 - back]);
          EXPECT_TRUE(refuses(r)) << back << " frames old: " << to_string(r);
          check = again;
        }
        EXPECT_EQ(receive(table_frame(*m, node, fmt, page, 40 % (wire::kAliveMax + 1), &rng)),
                  AliveResult::kOk);
      }
    }
  }
}

}  // namespace
}  // namespace mrm
