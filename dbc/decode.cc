// SPDX-License-Identifier: Apache-2.0
// Signals out of a frame's bytes: DBC bit numbering, sign extension, scaling,
// multiplexing.
#include "dbc/dbc.h"

namespace mrm {
namespace dbc {

std::optional<int64_t> extract_raw(const Signal& s, const uint8_t* data, size_t len) {
  if (s.length < 1 || s.length > 64) return std::nullopt;
  uint64_t raw = 0;
  if (s.byte_order == ByteOrder::kLittleEndian) {
    // Intel: start_bit is the LSB; bits go up through the bytes.
    for (uint32_t i = 0; i < s.length; ++i) {
      const uint32_t bit = s.start_bit + i;
      if (bit / 8 >= len) return std::nullopt;
      raw |= static_cast<uint64_t>((data[bit / 8] >> (bit % 8)) & 1u) << i;
    }
  } else {
    // Motorola: start_bit is the MSB; within a byte go down, then to the next
    // byte's bit 7 (DBC "sawtooth" numbering).
    uint32_t bit = s.start_bit;
    for (uint32_t i = 0; i < s.length; ++i) {
      if (bit / 8 >= len) return std::nullopt;
      raw = (raw << 1) | ((data[bit / 8] >> (bit % 8)) & 1u);
      bit = (bit % 8 == 0) ? bit + 15 : bit - 1;
    }
  }
  if (s.is_signed && s.length < 64 && (raw >> (s.length - 1)) & 1u) {
    raw |= ~((uint64_t{1} << s.length) - 1);
  }
  return static_cast<int64_t>(raw);
}

std::vector<SignalValue> decode(const Message& m, const uint8_t* data, size_t len) {
  std::vector<SignalValue> out;
  std::optional<int64_t> mux;
  if (const Signal* ms = m.multiplexer()) mux = extract_raw(*ms, data, len);
  for (const Signal& s : m.signals) {
    if (s.multiplexer_value && (!mux || *mux != static_cast<int64_t>(*s.multiplexer_value))) {
      continue;
    }
    const std::optional<int64_t> raw = extract_raw(s, data, len);
    if (!raw) continue;
    SignalValue v;
    v.signal = &s;
    v.raw = *raw;
    v.physical = (s.is_signed ? static_cast<double>(*raw)
                              : static_cast<double>(static_cast<uint64_t>(*raw))) *
                     s.factor +
                 s.offset;
    out.push_back(v);
  }
  return out;
}

const SignalValue* find(const std::vector<SignalValue>& values, std::string_view name) {
  for (const SignalValue& v : values) {
    if (v.signal && v.signal->name == name) return &v;
  }
  return nullptr;
}

}  // namespace dbc
}  // namespace mrm
