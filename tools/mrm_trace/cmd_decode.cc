// SPDX-License-Identifier: Apache-2.0
// mrm-trace decode: every frame through the codec and the DBC.
#include <chrono>
#include <cstdio>
#include <map>

#include "tools/mrm_trace/commands.h"
#include "trace/frame_decoder.h"
#include "trace/trace_input.h"

namespace mrm::trace {

namespace {
struct IssueList {  // per issue and id: how many, first lines (issues are rare: may allocate)
  uint64_t count = 0;
  std::vector<int> lines;
};
}  // namespace

int run_decode(const DecodeArgs& a) {
  dbc::ParseResult db;
  if (!a.no_dbc) {
    db = dbc::parse_file(a.dbc);
    if (!db.ok()) {
      std::fprintf(stderr, "mrm-trace decode: %s:%d: %s\n", a.dbc.c_str(), db.error->line,
                   db.error->message.c_str());
      return 2;
    }
  }
  std::string text, error;
  if (!read_input(a.file, &text, &error)) {
    std::fprintf(stderr, "mrm-trace decode: %s\n", error.c_str());
    return 2;
  }
  FrameDecoder dec(a.no_dbc ? nullptr : &db.db);
  std::map<std::pair<FrameIssue, uint32_t>, IssueList> issues;
  char buf[512];
  // Output through one big stdio buffer: printing, not parsing, dominates.
  static char outbuf[1 << 16];
  std::setvbuf(stdout, outbuf, _IOFBF, sizeof outbuf);
  const auto t0 = std::chrono::steady_clock::now();
  const WalkResult w = walk(text, [&](const candump::Entry& e, std::string_view line) {
    const FrameVerdict v = dec.decode(e.frame, a.quiet ? nullptr : buf, sizeof buf);
    if (!a.quiet) {
      std::fprintf(stdout, "%6d %.*s  %s\n", e.line, static_cast<int>(line.size()), line.data(),
                   buf);
    }
    if (v.issue != FrameIssue::kNone) {
      IssueList& l = issues[{v.issue, e.frame.id}];
      ++l.count;
      if (l.lines.size() < 5) l.lines.push_back(e.line);
    }
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fflush(stdout);
  if (!w.ok) {
    std::fprintf(stderr, "mrm-trace decode: %s:%d: %s\n",
                 a.file == "-" ? "<stdin>" : a.file.c_str(), w.error.line, w.error.message.c_str());
    return 2;
  }
  const DecodeStats& s = dec.stats();
  FILE* out = a.quiet ? stderr : stdout;
  std::fprintf(
      out,
      "%llu frames (%zu lines, %zu skipped): unknown id %llu, wrong length %llu, bad CRC "
      "%llu, bad field %llu, alive stale %llu, alive lost %llu frames, alive out of "
      "sequence %llu, DBC disagreements %llu, error frames %llu\n",
      static_cast<unsigned long long>(s.frames), w.lines, w.skipped,
      static_cast<unsigned long long>(s.unknown_id),
      static_cast<unsigned long long>(s.wrong_length), static_cast<unsigned long long>(s.bad_crc),
      static_cast<unsigned long long>(s.bad_field), static_cast<unsigned long long>(s.alive_stale),
      static_cast<unsigned long long>(s.alive_lost_frames),
      static_cast<unsigned long long>(s.alive_sequence),
      static_cast<unsigned long long>(s.dbc_mismatch),
      static_cast<unsigned long long>(s.error_frames));
  int listed = 0;
  for (const auto& [key, l] : issues) {
    if (listed++ >= a.max_listed) {
      std::fprintf(out, "  ... %zu more kinds\n",
                   issues.size() - static_cast<size_t>(a.max_listed));
      break;
    }
    std::fprintf(out, "  %-30s id 0x%03X: %llu frames, lines", to_string(key.first),
                 static_cast<unsigned>(key.second), static_cast<unsigned long long>(l.count));
    for (int ln : l.lines) std::fprintf(out, " %d", ln);
    std::fprintf(out, "%s\n", l.count > l.lines.size() ? " ..." : "");
  }
  if (a.stats) {
    std::fprintf(stderr, "decode: %llu frames in %.3f s: %.2f M frames/s (%.1f MB/s)\n",
                 static_cast<unsigned long long>(s.frames), wall, s.frames / wall / 1e6,
                 text.size() / wall / 1e6);
  }
  const bool bad = s.unknown_id || s.wrong_length || s.bad_crc || s.bad_field || s.dbc_mismatch;
  return bad ? 1 : 0;
}

}  // namespace mrm::trace
