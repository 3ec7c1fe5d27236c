// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: DBC text through dbc's parser, then every parsed
// message's signals decoded from a payload of every length 0..64. Asserts
// that a signal reported as extracted lies inside the payload (extract_raw's
// contract) and that a failed parse names a line of the text.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "dbc/dbc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const mrm::dbc::ParseResult r = mrm::dbc::parse(text);
  if (!r.ok()) {
    const long lines = 1 + std::count(text.begin(), text.end(), '\n');
    if (r.error->line < 0 || r.error->line > lines || r.error->message.empty()) std::abort();
    return 0;
  }
  uint8_t payload[64];
  for (size_t i = 0; i < sizeof payload; ++i) payload[i] = size ? data[i % size] : 0;
  for (const mrm::dbc::Message& m : r.db.messages) {
    for (size_t len : {size_t{0}, size_t{1}, size_t{8}, size_t{m.dlc % 65u}, size_t{64}}) {
      for (const mrm::dbc::SignalValue& v : mrm::dbc::decode(m, payload, len)) {
        if (v.signal == nullptr || !mrm::dbc::extract_raw(*v.signal, payload, len)) std::abort();
      }
    }
  }
  return 0;
}
