// SPDX-License-Identifier: Apache-2.0
// check_log_against_dbc: reads a `candump -l` / `-L` log (mrm_candump) and
// decodes every frame through a DBC (mrm_dbc), so a recording of the bench
// proves that what is on the wire is what config/mrm.dbc says.
//
//   check_log_against_dbc --dbc config/mrm.dbc --log bus.log
//       [--expect SYNC=2000 ...] [--at-least STATUS_J1=1 ...] [--allow-e2e-rejects N]
//
// Fails (exit 1) on: a malformed log line; a frame whose id is not in the DBC;
// a length that differs from the DBC's DLC; a signal that does not fit; an
// error / remote / FD frame (the bench sends none). Independently of the DBC,
// every frame also goes through the firmware codec (CRC, alive, fields): more
// than --allow-e2e-rejects codec rejections fail too (injection tests put a
// known number of bad frames on the bus). Prints a count per message.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "candump/candump.h"
#include "dbc/dbc.h"
#include "firmware/protocol/codec.h"
#include "tests/support/decode_result.h"

namespace {

struct Expectation {
  std::string name;
  uint64_t count;
  bool exact;
};

bool parse_expectation(const char* arg, bool exact, std::vector<Expectation>* out) {
  const std::string s = arg;
  const size_t eq = s.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(s.c_str() + eq + 1, &end, 10);
  if (*end != '\0') return false;
  out->push_back({s.substr(0, eq), n, exact});
  return true;
}

// The firmware's own verdict on a frame (CRC, length, field ranges).
mrm::DecodeResult codec_check(const mrm::CanFrame& f, mrm::BusFormat fmt) {
  const mrm::FrameKind k = mrm::classify(f.id);
  switch (k.type) {
    case mrm::MessageType::kNmt: {
      mrm::NmtMsg m;
      return mrm::decode_nmt(f, &m, fmt);
    }
    case mrm::MessageType::kSync: {
      mrm::SyncMsg m;
      return mrm::decode_sync(f, &m, fmt);
    }
    case mrm::MessageType::kSensor:
      return mrm::test::decode_result<mrm::SensorMsg, mrm::decode_sensor>(f, k.node, fmt);
    case mrm::MessageType::kCommand:
      return mrm::test::decode_result<mrm::CommandMsg, mrm::decode_command>(f, k.node, fmt);
    case mrm::MessageType::kStatus:
      return mrm::test::decode_result<mrm::StatusMsg, mrm::decode_status>(f, k.node, fmt);
    case mrm::MessageType::kEmcy:
      return mrm::test::decode_result<mrm::EmcyMsg, mrm::decode_emcy>(f, k.node, fmt);
    case mrm::MessageType::kHeartbeat:
      return mrm::test::decode_result<mrm::HeartbeatMsg, mrm::decode_heartbeat>(f, k.node, fmt);
    default:
      return mrm::DecodeResult::kWrongId;
  }
}

int usage() {
  std::fprintf(stderr,
               "usage: check_log_against_dbc --dbc FILE --log FILE [--expect MSG=N]... "
               "[--at-least MSG=N]... [--allow-e2e-rejects N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dbc_path, log_path;
  std::vector<Expectation> expect;
  uint64_t allow_rejects = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    const char* v = argv[++i];
    if (a == "--dbc") {
      dbc_path = v;
    } else if (a == "--log") {
      log_path = v;
    } else if (a == "--expect" || a == "--at-least") {
      if (!parse_expectation(v, a == "--expect", &expect)) return usage();
    } else if (a == "--allow-e2e-rejects") {
      allow_rejects = std::strtoull(v, nullptr, 10);
    } else {
      return usage();
    }
  }
  if (dbc_path.empty() || log_path.empty()) return usage();

  const mrm::dbc::ParseResult db = mrm::dbc::parse_file(dbc_path);
  if (!db.ok()) {
    std::fprintf(stderr, "%s:%d: %s\n", dbc_path.c_str(), db.error->line,
                 db.error->message.c_str());
    return 2;
  }
  const mrm::candump::ParseResult log = mrm::candump::parse_file(log_path);
  int failures = 0;
  for (const auto& e : log.errors) {
    std::fprintf(stderr, "%s:%d: %s\n", log_path.c_str(), e.line, e.message.c_str());
    ++failures;
  }
  std::map<std::string, uint64_t> counts;
  std::map<std::string, uint64_t> rejects;  // codec verdicts other than kOk
  uint64_t codec_rejects = 0;
  for (const auto& e : log.entries) {
    const mrm::CanFrame& f = e.frame;
    const std::string text = mrm::candump::format_frame(f, e.fd_flags, e.len8_dlc);
    auto bad = [&](const std::string& why) {
      // Cap the noise; the count is what matters after the first few.
      if (failures < 20) {
        std::fprintf(stderr, "%s:%d: %s: %s\n", log_path.c_str(), e.line, text.c_str(),
                     why.c_str());
      }
      ++failures;
    };
    if (f.flags & (mrm::CanFrame::kFlagError | mrm::CanFrame::kFlagRemote)) {
      bad("error / remote frame: the bench sends none");
      continue;
    }
    const mrm::dbc::Message* m = db.db.message(f.id, f.flags & mrm::CanFrame::kFlagExtended);
    if (!m) {
      bad("id not in " + dbc_path);
      continue;
    }
    // The DBC's frame format (config/mrm_fd.dbc: VFrameFormat 14 = StandardCAN_FD,
    // CANFD_BRS 1) is the one the frame must have.
    auto attr = [&](const char* name) {
      const auto it = m->attributes.find(name);
      return it == m->attributes.end() ? std::string() : it->second;
    };
    const bool want_fd = attr("VFrameFormat") == "14";
    const bool want_brs = want_fd && attr("CANFD_BRS") == "1";
    const bool is_fd = f.flags & mrm::CanFrame::kFlagFd, is_brs = f.flags & mrm::CanFrame::kFlagBrs;
    if (is_fd != want_fd || is_brs != want_brs) {
      bad(m->name + ": a " +
          (is_fd ? (is_brs ? "CAN FD frame with BRS" : "CAN FD frame without BRS")
                 : "classic frame") +
          ", the DBC says " + (want_fd ? "CAN FD with BRS" : "classic"));
      continue;
    }
    if (f.len != m->dlc) {
      bad(m->name + ": " + std::to_string(f.len) + " bytes, the DBC says " +
          std::to_string(m->dlc));
      continue;
    }
    // Every plain signal must decode (the multiplexed ones only on their page).
    size_t plain = 0;
    for (const auto& s : m->signals) plain += s.multiplexer_value.has_value() ? 0 : 1;
    const std::vector<mrm::dbc::SignalValue> values = mrm::dbc::decode(*m, f.data, f.len);
    if (values.size() < plain) {
      bad(m->name + ": only " + std::to_string(values.size()) + " of " + std::to_string(plain) +
          " signals decode");
      continue;
    }
    ++counts[m->name];
    const mrm::DecodeResult r = codec_check(f, mrm::format_of(f));
    if (r != mrm::DecodeResult::kOk) {
      ++codec_rejects;
      ++rejects[m->name + " " + mrm::to_string(r)];
    }
  }
  std::printf("%-14s %10s\n", "message", "frames");
  uint64_t total = 0;
  for (const auto& [name, n] : counts) {
    std::printf("%-14s %10llu\n", name.c_str(), static_cast<unsigned long long>(n));
    total += n;
  }
  std::printf("%-14s %10llu  (%zu log lines skipped, %zu malformed)\n", "total",
              static_cast<unsigned long long>(total), log.skipped, log.errors.size());
  for (const auto& [what, n] : rejects) {
    std::printf("codec rejects: %-28s %llu\n", what.c_str(), static_cast<unsigned long long>(n));
  }
  if (codec_rejects > allow_rejects) {
    std::fprintf(stderr, "%llu frames fail the firmware codec (allowed %llu)\n",
                 static_cast<unsigned long long>(codec_rejects),
                 static_cast<unsigned long long>(allow_rejects));
    ++failures;
  }
  for (const Expectation& x : expect) {
    const uint64_t n = counts.count(x.name) ? counts[x.name] : 0;
    if (x.exact ? n != x.count : n < x.count) {
      std::fprintf(stderr, "%s: %llu frames, expected %s%llu\n", x.name.c_str(),
                   static_cast<unsigned long long>(n), x.exact ? "" : "at least ",
                   static_cast<unsigned long long>(x.count));
      ++failures;
    }
  }
  if (total == 0) {
    std::fprintf(stderr, "%s: no frames\n", log_path.c_str());
    ++failures;
  }
  if (failures) std::fprintf(stderr, "FAIL: %d problem(s)\n", failures);
  return failures ? 1 : 0;
}
