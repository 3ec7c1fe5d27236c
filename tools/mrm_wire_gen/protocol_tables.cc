// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_wire_gen/protocol_tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <vector>

#include "firmware/protocol/enums.h"
#include "firmware/protocol/wire_table.h"
#include "tools/mrm_wire_gen/value_tables.h"

namespace mrm::wire_gen {
namespace {

using wire::Message;
using wire::Signal;

std::string id_text(const Message& m) {
  return fmt::format("0x{:03X}{}", m.base_id, m.per_node ? "+N" : "");
}

std::string type_text(const Signal& s) {
  if (s.bits == 1) return "bit";
  return fmt::format("{}{}", s.is_signed ? "int" : "u", s.bits);
}

std::string place_text(const Signal& s) {
  const int first = s.start_bit / 8, last = (s.start_bit + s.bits - 1) / 8;
  std::string bytes = first == last ? fmt::format("{}", first) : fmt::format("{}-{}", first, last);
  if (s.start_bit % 8 == 0 && s.bits % 8 == 0) return bytes + " |";
  const int b0 = s.start_bit % 8, b1 = b0 + s.bits - 1;
  return bytes + " | " + (b0 == b1 ? fmt::format("{}", b0) : fmt::format("{}-{}", b0, b1));
}

std::string range_text(const Signal& s) {
  if (s.lsb != 1.0) {
    return fmt::format("±{} counts = ±{:.10g} {}", s.max_raw,
                       static_cast<double>(s.max_raw) * s.lsb, s.unit);
  }
  return fmt::format("{}..{}{}", s.min_raw, s.max_raw, *s.unit ? std::string(" ") + s.unit : "");
}

std::string meaning_text(const Signal& s) {
  std::string t = s.doc;
  const std::vector<ValueRow>& rows = value_rows(s.values);
  if (!rows.empty()) {
    t += " Values:";
    const char* sep = " ";
    for (const ValueRow& r : rows) {
      // EMCY codes read as CANopen writes them: hex.
      t += s.values == wire::Values::kEmcyCode ? fmt::format("{}0x{:04X} {}", sep, r.value, r.name)
                                               : fmt::format("{}{} {}", sep, r.value, r.name);
      sep = ", ";
    }
    t += '.';
  }
  return t;
}

// Bits of the frame no signal of `page` covers, as rows "reserved, must be 0".
std::vector<std::pair<int, int>> reserved_runs(const Message& m, int page) {
  std::vector<bool> used(8 * m.dlc, false);
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    const Signal& s = m.signals[i];
    if (!wire::pages_meet(s.page, static_cast<int8_t>(page))) continue;
    for (int b = s.start_bit; b < s.start_bit + s.bits; ++b) used[b] = true;
  }
  std::vector<std::pair<int, int>> runs;
  for (int b = 0; b < 8 * m.dlc; ++b) {
    if (used[b]) continue;
    // A run stays within one byte, so that it reads as "byte k, bits a-b".
    if (!runs.empty() && runs.back().second == b - 1 && (b % 8) != 0) {
      runs.back().second = b;
    } else {
      runs.push_back({b, b});
    }
  }
  return runs;
}

std::string frame_table(const Message& m) {
  const bool mux = std::any_of(m.signals, m.signals + m.signal_count,
                               [](const Signal& s) { return s.page == wire::kMultiplexer; });
  std::string o = mux ? "| page | byte | bits | signal | type | LSB | range | meaning |\n"
                        "| --- | --- | --- | --- | --- | --- | --- | --- |\n"
                      : "| byte | bits | signal | type | LSB | range | meaning |\n"
                        "| --- | --- | --- | --- | --- | --- | --- |\n";
  auto page_col = [&](int8_t p) {
    if (!mux) return std::string();
    if (p == wire::kMultiplexer) return std::string("| mux ");
    if (p == wire::kEveryPage) return std::string("| all ");
    return fmt::format("| {} ", p);
  };
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    const Signal& s = m.signals[i];
    o += fmt::format("{}| {} | {} | {} | {} | {} | {} |\n", page_col(s.page), place_text(s), s.name,
                     type_text(s),
                     s.lsb != 1.0 ? fmt::format("{:.10g} {}", s.lsb, s.unit) : std::string(),
                     range_text(s), meaning_text(s));
  }
  int pages = 1;
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    if (m.signals[i].page == wire::kMultiplexer) pages = static_cast<int>(m.signals[i].max_raw) + 1;
  }
  for (int p = 0; p < pages; ++p) {
    for (const auto& [a, b] : reserved_runs(m, mux ? p : wire::kEveryPage)) {
      Signal r{"(reserved)",
               static_cast<uint8_t>(a),
               static_cast<uint8_t>(b - a + 1),
               false,
               1,
               0,
               0,
               "",
               0,
               false,
               wire::Values::kNone,
               ""};
      o += fmt::format("{}| {} | (reserved) | | | | must be 0 |\n",
                       mux ? fmt::format("| {} ", p) : std::string(), place_text(r));
    }
  }
  return o;
}

std::string frames_table() {
  std::string o =
      "| frame | COB-ID | DLC | DLC on CAN FD (BRS) | authenticated (FD) | from → to | period | "
      "E2E "
      "|\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Message& m : wire::kMessages) {
    std::string from_to = m.path;
    const size_t arrow = from_to.find("->");
    if (arrow != std::string::npos) from_to.replace(arrow, 2, "→");
    o += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", m.name, id_text(m), m.dlc,
                     m.fd_dlc, m.auth_dlc ? fmt::format("{}", m.auth_dlc) : std::string("no"),
                     from_to, m.cycle_ms ? fmt::format("{} ms", m.cycle_ms) : std::string("event"),
                     m.e2e ? "CRC + alive" : "no");
  }
  return o;
}

std::string error_register_text(uint8_t reg) {
  static const std::pair<uint8_t, const char*> kBits[] = {
#define MRM_BIT(name, bit, text) {bit, text},
      MRM_WIRE_ERROR_REGISTER_BITS(MRM_BIT)
#undef MRM_BIT
  };
  std::string t = fmt::format("0x{:02X}", reg);
  const char* sep = " ";
  for (const auto& [bit, text] : kBits) {
    if (reg & bit) {
      t += sep;
      t += text;
      sep = "+";
    }
  }
  return t;
}

std::string faults_table() {
  std::string o =
      "| fault | # | EMCY code | error register | meaning |\n| --- | --- | --- | --- | --- |\n";
  for (const ValueRow& r : value_rows(wire::Values::kFaultCode)) {
    const FaultCode f = static_cast<FaultCode>(r.value);
    const EmcyCode e = emcy_code_for(f);
    o += fmt::format("| {} | {} | 0x{:04X} {} | {} | {} |\n", r.name, r.value,
                     static_cast<unsigned>(e), to_string(e),
                     error_register_text(error_register_for(f)), r.meaning);
  }
  return o;
}

// The fields an authenticated frame adds after its FD bytes (bytes between
// are 0 and covered by the Mac).
std::string auth_table() {
  std::string o = fmt::format(
      "Mac: {} bits (truncated AES-128-CMAC), the frame's last bytes. Freshness carried by "
      "SENSOR, COMMAND and EMCY: {} bits (their Cycle signal); SYNC and NMT carry all 64 bits "
      "(Epoch: {} bits). A receiver that refuses {} frames within {} cycles sends an EMCY "
      "(auth_failures).\n\n| frame | length | byte | signal | meaning |\n| --- | --- | --- | "
      "--- | --- |\n",
      wire::kAuthMacBits, wire::kAuthFreshnessBits, wire::kAuthEpochBits, wire::kAuthFailFrames,
      wire::kAuthFailWindowCycles);
  for (const Message& m : wire::kMessages) {
    for (uint8_t i = 0; i < m.auth_signal_count; ++i) {
      const Signal& s = m.auth_signals[i];
      o += fmt::format("| {} | {} | {} {} | {} |\n", m.name, m.auth_dlc, place_text(s), s.name,
                       s.doc);
    }
  }
  return o;
}

}  // namespace

std::map<std::string, std::string> protocol_tables() {
  std::map<std::string, std::string> t;
  t["auth"] = auth_table();
  t["frames"] = frames_table();
  t["faults"] = faults_table();
  for (const Message& m : wire::kMessages) t[m.name] = frame_table(m);
  return t;
}

bool splice_tables(const std::string& doc, const std::map<std::string, std::string>& tables,
                   std::string* out, std::string* error) {
  static const std::string kOpen = "<!-- wire-table: ", kClose = "<!-- /wire-table -->";
  std::set<std::string> seen;
  out->clear();
  size_t pos = 0;
  while (true) {
    const size_t open = doc.find(kOpen, pos);
    if (open == std::string::npos) break;
    const size_t key_end = doc.find(" -->", open);
    const size_t close = doc.find(kClose, open);
    const int line = 1 + static_cast<int>(std::count(doc.begin(), doc.begin() + open, '\n'));
    if (key_end == std::string::npos || close == std::string::npos || close < key_end) {
      *error = fmt::format("line {}: a wire-table block is not closed by {}", line, kClose);
      return false;
    }
    const std::string key = doc.substr(open + kOpen.size(), key_end - open - kOpen.size());
    auto it = tables.find(key);
    if (it == tables.end()) {
      *error = fmt::format("line {}: no table is called '{}'", line, key);
      return false;
    }
    seen.insert(key);
    *out += doc.substr(pos, key_end + 4 - pos);
    *out += "\n" + it->second;
    *out += kClose;
    pos = close + kClose.size();
  }
  *out += doc.substr(pos);
  for (const auto& [key, text] : tables) {
    if (!seen.count(key)) {
      *error = fmt::format("table '{}' has no `{}{} -->` block", key, kOpen, key);
      return false;
    }
  }
  return true;
}

}  // namespace mrm::wire_gen
