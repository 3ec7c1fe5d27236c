// SPDX-License-Identifier: Apache-2.0
#include "trace/inject_plan.h"

#include <charconv>

#include "candump/candump.h"

namespace mrm::trace {

namespace {

std::string_view next_token(std::string_view* s) {
  size_t b = s->find_first_not_of(" \t");
  if (b == std::string_view::npos) {
    *s = {};
    return {};
  }
  size_t e = s->find_first_of(" \t", b);
  if (e == std::string_view::npos) e = s->size();
  const std::string_view tok = s->substr(b, e - b);
  s->remove_prefix(e);
  return tok;
}

bool valid_name(std::string_view n) {
  if (n.empty()) return false;
  for (char c : n) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

bool parse_id(std::string_view hex, uint32_t* id) {
  if (hex.empty() || hex.size() > 8) return false;
  const auto r = std::from_chars(hex.data(), hex.data() + hex.size(), *id, 16);
  return r.ec == std::errc() && r.ptr == hex.data() + hex.size() && *id <= 0x1FFFFFFF;
}

}  // namespace

bool parse_inject_plan(std::string_view text, std::vector<Injection>* out, std::string* error) {
  out->clear();
  int line_no = 0;
  uint32_t last_sync = 0;
  while (!text.empty()) {
    const size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const size_t hash = line.find_first_not_of(" \t");
    if (hash == std::string_view::npos || line[hash] == '#') continue;
    const std::string where = std::to_string(line_no) + ": ";
    const std::string_view sync_tok = next_token(&line);
    const std::string_view name_tok = next_token(&line);
    const std::string_view frame_tok = next_token(&line);
    if (frame_tok.empty() || !next_token(&line).empty()) {
      *error = where + "expected 'SYNC NAME FRAME' (three fields)";
      return false;
    }
    Injection inj;
    inj.line = line_no;
    const auto r = std::from_chars(sync_tok.data(), sync_tok.data() + sync_tok.size(), inj.sync);
    if (r.ec != std::errc() || r.ptr != sync_tok.data() + sync_tok.size()) {
      *error = where + "SYNC '" + std::string(sync_tok) + "' is not a counter (0..4294967295)";
      return false;
    }
    if (!out->empty() && inj.sync < last_sync) {
      *error = where + "SYNC " + std::to_string(inj.sync) + " goes back (the line before has " +
               std::to_string(last_sync) + ")";
      return false;
    }
    last_sync = inj.sync;
    if (!valid_name(name_tok)) {
      *error = where + "NAME '" + std::string(name_tok) + "': use letters, digits, _ . -";
      return false;
    }
    inj.name = std::string(name_tok);
    const size_t colon = frame_tok.find(':');
    if (colon != std::string_view::npos) {
      const std::string_view kind = frame_tok.substr(0, colon);
      if (kind == "replay") {
        inj.kind = Injection::Kind::kReplay;
      } else if (kind == "badcrc") {
        inj.kind = Injection::Kind::kBadCrc;
      } else {
        *error = where + "'" + std::string(kind) + ":' is not replay: or badcrc:";
        return false;
      }
      if (!parse_id(frame_tok.substr(colon + 1), &inj.source)) {
        *error = where + "'" + std::string(frame_tok.substr(colon + 1)) +
                 "' is not a CAN id (hex, up to 1FFFFFFF)";
        return false;
      }
    } else {
      uint8_t fd_flags = 0, len8 = 0;
      std::string why;
      if (!candump::parse_frame(frame_tok, &inj.frame, &fd_flags, &len8, &why)) {
        *error = where + "frame '" + std::string(frame_tok) + "': " + why;
        return false;
      }
    }
    out->push_back(std::move(inj));
  }
  return true;
}

bool injection_frame(const Injection& inj, const CanFrame* last_seen, CanFrame* out) {
  if (inj.kind == Injection::Kind::kLiteral) {
    *out = inj.frame;
    return true;
  }
  if (last_seen == nullptr) return false;
  *out = *last_seen;
  if (inj.kind == Injection::Kind::kBadCrc) {
    if (out->len == 0) return false;
    out->data[out->len - 1] ^= 0xFF;
  }
  return true;
}

}  // namespace mrm::trace
