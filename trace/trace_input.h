// SPDX-License-Identifier: Apache-2.0
// Reads a candump log (a file or "-" for stdin) into memory in one go and
// walks its lines through mrm_candump's parse_line, reusing one Entry: no
// allocation per line (the interface name fits the string's small buffer),
// no stream per line. Used by decode, analyze, resim and busload.
#pragma once

#include <cstring>
#include <string>
#include <string_view>

#include "candump/candump.h"

namespace mrm::trace {

// The whole input; false with *error on an unreadable file.
bool read_input(const std::string& path, std::string* text, std::string* error);

struct WalkResult {
  size_t lines = 0, frames = 0, skipped = 0;
  bool ok = true;
  candump::Error error;  // the first malformed line (walk stops there)
};

// Calls on_frame(const candump::Entry&, std::string_view line) for every
// frame line, in order.
// Stops at the first malformed line: a trace with a bad line is not trusted.
template <class F>
WalkResult walk(std::string_view text, F&& on_frame) {
  WalkResult w;
  candump::Entry e;
  const char* p = text.data();
  const char* const end = p + text.size();
  int line_no = 0;
  while (p < end) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    const char* stop = nl ? nl : end;
    ++line_no;
    ++w.lines;
    switch (candump::parse_line(std::string_view(p, static_cast<size_t>(stop - p)), line_no, &e,
                                &w.error)) {
      case candump::LineStatus::kFrame:
        ++w.frames;
        on_frame(static_cast<const candump::Entry&>(e),
                 std::string_view(p, static_cast<size_t>(stop - p)));
        break;
      case candump::LineStatus::kSkipped:
        ++w.skipped;
        break;
      case candump::LineStatus::kError:
        w.ok = false;
        if (w.error.line == 0) w.error.line = line_no;
        return w;
    }
    p = nl ? nl + 1 : end;
  }
  return w;
}

}  // namespace mrm::trace
