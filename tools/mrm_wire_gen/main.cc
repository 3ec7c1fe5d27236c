// SPDX-License-Identifier: Apache-2.0
// mrm-wire-gen: writes the files that describe the wire from the one table
// (firmware/protocol/wire_table.h, wire_values.h): config/mrm.dbc and the
// generated tables of firmware/protocol/PROTOCOL.md. `--check` is what the
// test runs: it fails, naming the file and the first line that differs, when
// a committed file is not what the table generates.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/args.h"
#include "cli/parse.h"
#include "tools/mrm_wire_gen/dbc_writer.h"
#include "tools/mrm_wire_gen/protocol_tables.h"

namespace {

bool read_file(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

// Writes PATH.tmp, then renames it: never a half-written file.
bool write_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out || !(out << text) || !out.flush()) {
      std::remove(tmp.c_str());
      return false;
    }
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

int first_difference(const std::string& a, const std::string& b) {
  int line = 1;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i] != b[i]) return line;
    if (a[i] == '\n') ++line;
  }
  return line;
}

struct Target {
  std::string path;
  std::string want;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Writes config/mrm.dbc and PROTOCOL.md's frame tables from the wire table "
      "(firmware/protocol/wire_table.h, wire_values.h)."};
  bool dbc = false, dbc_fd = false;
  std::string protocol, write_root, check_root;
  auto* g = app.add_option_group("what");
  g->add_flag("--dbc", dbc, "print the DBC on stdout");
  g->add_flag("--dbc-fd", dbc_fd, "print the CAN FD DBC on stdout");
  g->add_option("--protocol", protocol,
                "print this PROTOCOL.md with its wire-table blocks regenerated")
      ->check(mrm::cli::input_file(false));
  g->add_option("--write", write_root,
                "rewrite SRC/config/mrm.dbc, mrm_fd.dbc, mrm_fd_auth.dbc and "
                "SRC/firmware/protocol/PROTOCOL.md")
      ->check(CLI::ExistingDirectory);
  g->add_option("--check", check_root, "exit 1 if those files differ from what the table generates")
      ->check(CLI::ExistingDirectory);
  g->require_option(1);
  MRM_CLI_PARSE(app, argc, argv);

  if (dbc || dbc_fd) {
    std::fputs(
        mrm::wire_gen::dbc_text(dbc_fd ? mrm::wire::BusFormat::kFd : mrm::wire::BusFormat::kClassic)
            .c_str(),
        stdout);
    return 0;
  }
  const std::string root = !write_root.empty() ? write_root : check_root;
  const std::string doc_path =
      !protocol.empty() ? protocol : root + "/firmware/protocol/PROTOCOL.md";
  std::string doc, spliced, error;
  if (!read_file(doc_path, &doc)) {
    std::fprintf(stderr, "mrm-wire-gen: cannot read %s\n", doc_path.c_str());
    return 2;
  }
  if (!mrm::wire_gen::splice_tables(doc, mrm::wire_gen::protocol_tables(), &spliced, &error)) {
    std::fprintf(stderr, "mrm-wire-gen: %s: %s\n", doc_path.c_str(), error.c_str());
    return 2;
  }
  if (!protocol.empty()) {
    std::fputs(spliced.c_str(), stdout);
    return 0;
  }
  const Target targets[] = {
      {root + "/config/mrm.dbc", mrm::wire_gen::dbc_text(mrm::wire::BusFormat::kClassic)},
      {root + "/config/mrm_fd.dbc", mrm::wire_gen::dbc_text(mrm::wire::BusFormat::kFd)},
      {root + "/config/mrm_fd_auth.dbc", mrm::wire_gen::dbc_text(mrm::wire::BusFormat::kFd, true)},
      {doc_path, spliced}};
  int differ = 0;
  for (const Target& t : targets) {
    std::string have;
    const bool exists = read_file(t.path, &have);
    if (exists && have == t.want) continue;
    if (!write_root.empty()) {
      if (!write_file(t.path, t.want)) {
        std::fprintf(stderr, "mrm-wire-gen: cannot write %s\n", t.path.c_str());
        return 2;
      }
      std::printf("mrm-wire-gen: wrote %s\n", t.path.c_str());
      continue;
    }
    ++differ;
    if (!exists) {
      std::fprintf(stderr, "mrm-wire-gen: %s is missing\n", t.path.c_str());
    } else {
      std::fprintf(stderr,
                   "mrm-wire-gen: %s:%d differs from what the wire table generates; run "
                   "`mrm-wire-gen --write %s` and commit the result\n",
                   t.path.c_str(), first_difference(have, t.want), root.c_str());
    }
  }
  if (differ == 0 && !check_root.empty()) {
    std::printf(
        "mrm-wire-gen: config/mrm.dbc, mrm_fd.dbc, mrm_fd_auth.dbc and PROTOCOL.md match the wire "
        "table\n");
  }
  return differ ? 1 : 0;
}
