// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: a can-utils log through candump's parser. Asserts
// that every error names a line of the text, and that each parsed entry
// written back with format_line() parses to the same frame and timestamp
// (what mrm-trace's record/replay relies on).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "candump/candump.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const mrm::candump::ParseResult r = mrm::candump::parse(text, 20);
  const long lines = 1 + std::count(text.begin(), text.end(), '\n');
  for (const mrm::candump::Error& e : r.errors) {
    if (e.line < 1 || e.line > lines || e.message.empty()) std::abort();
  }
  for (const mrm::candump::Entry& e : r.entries) {
    const std::string line = mrm::candump::format_line(e);
    mrm::candump::Entry back;
    mrm::candump::Error err;
    if (mrm::candump::parse_line(line, 1, &back, &err) != mrm::candump::LineStatus::kFrame)
      std::abort();
    const mrm::CanFrame &a = e.frame, &b = back.frame;
    if (a.id != b.id || a.flags != b.flags || a.len != b.len ||
        std::memcmp(a.data, b.data, a.len) != 0 || e.timestamp_ns() != back.timestamp_ns() ||
        e.iface != back.iface)
      std::abort();
  }
  return 0;
}
