// SPDX-License-Identifier: Apache-2.0
// A small DBC reader for the project's tools and tests (not for the control
// path: it allocates). Parses BU_, BO_, SG_ (with M / mN multiplexing), VAL_,
// CM_ and BA_ "..." BO_ attributes; skips every other statement. Follows the
// syntax cantools accepts. Errors carry the 1-based line number.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mrm {
namespace dbc {

enum class ByteOrder : uint8_t { kLittleEndian, kBigEndian };  // @1 Intel, @0 Motorola

struct Signal {
  std::string name;
  uint32_t start_bit = 0;  // DBC numbering: LSB for Intel, MSB for Motorola
  uint32_t length = 0;     // bits, 1..64
  ByteOrder byte_order = ByteOrder::kLittleEndian;
  bool is_signed = false;
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  bool is_multiplexer = false;                 // "M"
  std::optional<uint32_t> multiplexer_value;   // "mN": present only when the mux equals N
  std::map<int64_t, std::string> value_table;  // VAL_
  std::string comment;                         // CM_ SG_
};

struct Message {
  uint32_t id = 0;  // without the extended flag
  bool extended = false;
  std::string name;
  uint32_t dlc = 0;
  std::string transmitter;
  std::vector<Signal> signals;
  std::string comment;
  std::map<std::string, std::string> attributes;  // BA_ "name" BO_ id value;

  const Signal* signal(std::string_view name) const;
  const Signal* multiplexer() const;
  // GenMsgCycleTime in ms, 0 when not set.
  uint32_t cycle_time_ms() const;
};

struct Database {
  std::string version;
  std::vector<std::string> nodes;
  std::vector<Message> messages;
  std::string comment;

  const Message* message(uint32_t id, bool extended = false) const;
  const Message* message(std::string_view name) const;
};

struct ParseError {
  int line = 0;
  std::string message;
};

struct ParseResult {
  Database db;
  std::optional<ParseError> error;  // set on failure; db is then partial
  bool ok() const { return !error.has_value(); }
};

ParseResult parse(std::string_view text);
ParseResult parse_file(const std::string& path);

struct SignalValue {
  const Signal* signal = nullptr;
  int64_t raw = 0;        // sign-extended for signed signals
  double physical = 0.0;  // raw * factor + offset
};

// Extracts a signal's raw value; nullopt if any of its bits lies at or beyond
// len bytes.
std::optional<int64_t> extract_raw(const Signal& s, const uint8_t* data, size_t len);

// Decodes every signal present in the frame: the multiplexer and plain
// signals, plus the mN signals whose N equals the multiplexer's value. Signals
// that do not fit in len bytes are left out.
std::vector<SignalValue> decode(const Message& m, const uint8_t* data, size_t len);

// The value of a named signal in a decode() result, or nullptr.
const SignalValue* find(const std::vector<SignalValue>& values, std::string_view name);

}  // namespace dbc
}  // namespace mrm
