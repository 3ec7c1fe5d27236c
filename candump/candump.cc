// SPDX-License-Identifier: Apache-2.0
#include "candump/candump.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace mrm {
namespace candump {

namespace {

constexpr uint32_t kSffMask = 0x7FF;
constexpr uint32_t kEffMask = 0x1FFFFFFF;
constexpr uint32_t kErrMask = 0x1FFFFFFF;  // CAN_ERR_MASK: the error class bits
constexpr size_t kErrDlc = 8;              // CAN_ERR_DLC

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_space(s.front()))) s.remove_prefix(1);
  while (!s.empty() && (is_space(s.back()) || s.back() == '\r' || s.back() == '\n')) {
    s.remove_suffix(1);
  }
  return s;
}

// Splits off the next space-separated token; s keeps the rest.
std::string_view next_token(std::string_view* s) {
  while (!s->empty() && is_space(s->front())) s->remove_prefix(1);
  size_t n = 0;
  while (n < s->size() && !is_space((*s)[n])) ++n;
  std::string_view tok = s->substr(0, n);
  s->remove_prefix(n);
  return tok;
}

bool fail(std::string* error, std::string msg) {
  if (error) *error = std::move(msg);
  return false;
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// Data bytes: pairs of hex digits, optionally separated by '.'.
bool parse_data(std::string_view s, size_t max_len, uint8_t* data, uint8_t* len,
                std::string* error) {
  size_t n = 0;
  size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= s.size() || s[i + 1] == '.') {
      return fail(error, "odd number of hex digits in data " + quoted(s) + " (truncated byte)");
    }
    const int hi = hex_value(s[i]), lo = hex_value(s[i + 1]);
    if (hi < 0 || lo < 0) {
      const char bad = hi < 0 ? s[i] : s[i + 1];
      return fail(error, std::string("bad hex digit '") + bad + "' in data " + quoted(s));
    }
    if (n >= max_len) {
      return fail(error,
                  "data " + quoted(s) + " longer than " + std::to_string(max_len) + " bytes");
    }
    data[n++] = static_cast<uint8_t>(hi << 4 | lo);
    i += 2;
  }
  *len = static_cast<uint8_t>(n);
  return true;
}

bool parse_hex_u32(std::string_view s, uint32_t* out) {
  uint32_t v = 0;
  for (char c : s) {
    const int h = hex_value(c);
    if (h < 0) return false;
    v = v << 4 | static_cast<uint32_t>(h);
  }
  *out = v;
  return true;
}

bool parse_decimal(std::string_view s, uint64_t* out) {
  if (s.empty() || s.size() > 18) return false;
  uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<uint64_t>(c - '0');
  }
  *out = v;
  return true;
}

const char kHex[] = "0123456789ABCDEF";

void append_hex_byte(std::string* s, uint8_t b) {
  s->push_back(kHex[b >> 4]);
  s->push_back(kHex[b & 0xF]);
}

}  // namespace

int64_t Entry::timestamp_ns() const {
  const int64_t frac_ns = frac_digits == 9 ? frac : static_cast<int64_t>(frac) * 1000;
  return sec * 1'000'000'000 + frac_ns;
}

bool valid_fd_len(size_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}

bool parse_frame(std::string_view text, CanFrame* out, uint8_t* fd_flags, uint8_t* len8_dlc,
                 std::string* error) {
  const size_t hash = text.find('#');
  if (hash == std::string_view::npos) {
    return fail(error, "frame " + quoted(text) + " has no '#' between id and data");
  }
  const std::string_view id_text = text.substr(0, hash);
  std::string_view rest = text.substr(hash + 1);
  CanFrame f;
  uint32_t id = 0;
  if (!parse_hex_u32(id_text, &id) || id_text.empty()) {
    return fail(error, "bad hex in id " + quoted(id_text));
  }
  if (id_text.size() == 3) {
    if (id > kSffMask) return fail(error, "11-bit id " + quoted(id_text) + " above 7FF");
  } else if (id_text.size() == 8) {
    if (id & kErrFlag) {
      if (id & ~(kErrFlag | kErrMask)) {
        return fail(error, "error-frame id " + quoted(id_text) + " has bits above CAN_ERR_FLAG");
      }
      f.flags |= CanFrame::kFlagError;
      id &= kErrMask;
    } else if (id > kEffMask) {
      return fail(error, "29-bit id " + quoted(id_text) + " above 1FFFFFFF");
    } else {
      f.flags |= CanFrame::kFlagExtended;
    }
  } else {
    return fail(error, "id " + quoted(id_text) + " has " + std::to_string(id_text.size()) +
                           " hex digits (3 for 11-bit, 8 for 29-bit ids)");
  }
  f.id = id;
  uint8_t nibble = 0, raw_dlc = 0;
  if (!rest.empty() && rest.front() == '#') {  // CAN FD: "##<flags nibble><data>"
    if (f.flags & CanFrame::kFlagError) {
      return fail(error, "error frame " + quoted(text) + " cannot be CAN FD");
    }
    rest.remove_prefix(1);
    if (rest.empty()) return fail(error, "CAN FD frame " + quoted(text) + " has no flags nibble");
    const int h = hex_value(rest.front());
    if (h < 0) {
      return fail(error, std::string("bad hex digit '") + rest.front() + "' in CAN FD flags of " +
                             quoted(text));
    }
    nibble = static_cast<uint8_t>(h);
    rest.remove_prefix(1);
    f.flags |= CanFrame::kFlagFd;
    if (nibble & kFdBrs) f.flags |= CanFrame::kFlagBrs;
    if (!parse_data(rest, 64, f.data, &f.len, error)) return false;
    if (!valid_fd_len(f.len)) {
      return fail(error, "CAN FD frame " + quoted(text) + " has " + std::to_string(f.len) +
                             " bytes (valid: 0-8, 12, 16, 20, 24, 32, 48, 64)");
    }
  } else if (!rest.empty() && (rest.front() == 'R' || rest.front() == 'r')) {
    if (f.flags & CanFrame::kFlagError) {
      return fail(error, "error frame " + quoted(text) + " cannot be a remote frame");
    }
    f.flags |= CanFrame::kFlagRemote;
    rest.remove_prefix(1);
    if (!rest.empty()) {
      const int h = hex_value(rest.front());
      if (h < 0 || h > 8) {
        return fail(error, "remote frame " + quoted(text) + ": length must be one digit 0-8");
      }
      f.len = static_cast<uint8_t>(h);
      rest.remove_prefix(1);
    }
    if (!rest.empty()) {
      int dlc = -1;
      if (rest.size() == 2 && rest[0] == '_' && f.len == 8) dlc = hex_value(rest[1]);
      if (dlc < 9) return fail(error, "trailing " + quoted(rest) + " after remote frame");
      raw_dlc = static_cast<uint8_t>(dlc);
    }
  } else {
    const size_t us = rest.find('_');
    std::string_view data = rest.substr(0, us);
    if (!parse_data(data, 8, f.data, &f.len, error)) return false;
    if (us != std::string_view::npos) {
      const std::string_view d = rest.substr(us + 1);
      const int dlc = d.size() == 1 ? hex_value(d[0]) : -1;
      if (f.len != 8 || dlc < 9) {
        return fail(error,
                    "raw DLC " + quoted(rest.substr(us)) + " needs 8 data bytes and one digit 9-F");
      }
      raw_dlc = static_cast<uint8_t>(dlc);
    }
    if ((f.flags & CanFrame::kFlagError) && f.len != kErrDlc) {
      return fail(error, "error frame " + quoted(text) + " has " + std::to_string(f.len) +
                             " data bytes (CAN_ERR_DLC is 8)");
    }
  }
  *out = f;
  if (fd_flags) *fd_flags = nibble;
  if (len8_dlc) *len8_dlc = raw_dlc;
  return true;
}

LineStatus parse_line(std::string_view line, int line_no, Entry* out, Error* error) {
  auto err = [&](std::string msg) {
    if (error) *error = Error{line_no, std::move(msg)};
    return LineStatus::kError;
  };
  std::string_view s = trim(line);
  if (s.empty() || s.front() == '#' || s.substr(0, 10) == "DROPCOUNT:") return LineStatus::kSkipped;
  if (s.front() != '(') return err("expected '(' timestamp at the start of the line");
  const size_t close = s.find(')');
  if (close == std::string_view::npos) return err("timestamp has no closing ')' (truncated line?)");
  const std::string_view ts = s.substr(1, close - 1);
  const size_t dot = ts.find('.');
  uint64_t sec = 0, frac = 0;
  if (dot == std::string_view::npos || !parse_decimal(ts.substr(0, dot), &sec) ||
      !parse_decimal(ts.substr(dot + 1), &frac)) {
    return err("bad timestamp " + quoted(ts) + " (expected seconds.decimals)");
  }
  // Entry::timestamp_ns() must fit in int64 nanoseconds: up to 2262-04-11.
  constexpr uint64_t kMaxSeconds = (INT64_MAX - 999'999'999) / 1'000'000'000;
  if (sec > kMaxSeconds) {
    return err("timestamp " + quoted(ts) + " beyond " + std::to_string(kMaxSeconds) +
               " s (int64 nanoseconds)");
  }
  const size_t digits = ts.size() - dot - 1;
  if (digits != 6 && digits != 9) {
    return err("timestamp " + quoted(ts) + " has " + std::to_string(digits) +
               " decimals (6, or 9 with candump -N)");
  }
  std::string_view rest = s.substr(close + 1);
  if (!rest.empty() && !is_space(rest.front())) return err("no space after the timestamp");
  const std::string_view iface = next_token(&rest);
  if (iface.empty()) return err("truncated line: no interface name after the timestamp");
  const std::string_view frame = next_token(&rest);
  if (frame.empty()) return err("truncated line: no frame after interface " + quoted(iface));
  const std::string_view dir = next_token(&rest);
  if (!dir.empty() && dir != "R" && dir != "T") {
    return err("unexpected " + quoted(dir) + " after the frame");
  }
  if (!next_token(&rest).empty()) return err("unexpected text after the direction");
  Entry e;
  std::string why;
  if (!parse_frame(frame, &e.frame, &e.fd_flags, &e.len8_dlc, &why)) return err(why);
  e.sec = static_cast<int64_t>(sec);
  e.frac = static_cast<uint32_t>(frac);
  e.frac_digits = static_cast<uint8_t>(digits);
  e.iface = std::string(iface);
  e.direction = dir.empty() ? 0 : dir.front();
  e.line = line_no;
  *out = std::move(e);
  return LineStatus::kFrame;
}

ParseResult parse(std::string_view text, size_t max_errors) {
  ParseResult r;
  int line_no = 0;
  while (!text.empty()) {
    const size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    Entry e;
    Error err;
    switch (parse_line(line, line_no, &e, &err)) {
      case LineStatus::kFrame:
        r.entries.push_back(std::move(e));
        break;
      case LineStatus::kSkipped:
        ++r.skipped;
        break;
      case LineStatus::kError:
        if (r.errors.size() < max_errors) r.errors.push_back(std::move(err));
        break;
    }
  }
  return r;
}

ParseResult parse_file(const std::string& path, size_t max_errors) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    ParseResult r;
    r.errors.push_back(Error{0, "cannot open " + path + ": " + std::strerror(errno)});
    return r;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse(ss.str(), max_errors);
}

std::string format_frame(const CanFrame& f, uint8_t fd_flags, uint8_t len8_dlc) {
  char id[16];
  if (f.flags & CanFrame::kFlagError) {
    std::snprintf(id, sizeof id, "%08X", (f.id & kErrMask) | kErrFlag);
  } else if (f.flags & CanFrame::kFlagExtended) {
    std::snprintf(id, sizeof id, "%08X", f.id & kEffMask);
  } else {
    std::snprintf(id, sizeof id, "%03X", f.id & kSffMask);
  }
  std::string s = id;
  s.push_back('#');
  const bool fd = f.flags & CanFrame::kFlagFd;
  if (fd) {
    s.push_back('#');
    uint8_t nibble = fd_flags & 0xF;
    if (f.flags & CanFrame::kFlagBrs) nibble |= kFdBrs;
    s.push_back(kHex[nibble]);
  } else if (f.flags & CanFrame::kFlagRemote) {
    s.push_back('R');
    if (f.len && f.len <= 8) s.push_back(kHex[f.len]);
    if (f.len == 8 && len8_dlc > 8 && len8_dlc <= 15) {
      s.push_back('_');
      s.push_back(kHex[len8_dlc]);
    }
    return s;
  }
  const size_t n = f.len > (fd ? 64 : 8) ? (fd ? 64 : 8) : f.len;
  for (size_t i = 0; i < n; ++i) append_hex_byte(&s, f.data[i]);
  if (!fd && n == 8 && len8_dlc > 8 && len8_dlc <= 15) {
    s.push_back('_');
    s.push_back(kHex[len8_dlc]);
  }
  return s;
}

std::string format_line(const Entry& e) {
  char ts[48];
  if (e.frac_digits == 9) {
    std::snprintf(ts, sizeof ts, "(%010lld.%09u) ", static_cast<long long>(e.sec), e.frac);
  } else {
    std::snprintf(ts, sizeof ts, "(%010lld.%06u) ", static_cast<long long>(e.sec), e.frac);
  }
  std::string s = ts;
  s += e.iface;
  s.push_back(' ');
  s += format_frame(e.frame, e.fd_flags, e.len8_dlc);
  if (e.direction) {
    s.push_back(' ');
    s.push_back(e.direction);
  }
  return s;
}

}  // namespace candump
}  // namespace mrm
