// SPDX-License-Identifier: Apache-2.0
// The command line parsed the same way by every program: --help exits 0;
// every mistake (an unknown flag or subcommand, a missing value, a value out
// of its range, a path that cannot be written) prints one line
// "PROGRAM: --flag VALUE: reason" and exits 2 (kUsage), never CLI11's own
// codes (104-109).
#pragma once

#include <CLI/CLI.hpp>

namespace mrm::cli {

constexpr int kUsage = 2;  // bad input: a flag, a value, a config file
constexpr int kGoOn = -1;  // parse(): the command line is good

// Parses argv into `app`; returns kGoOn, or the exit status (0 after --help,
// kUsage after a mistake, the message printed on stderr).
int parse(CLI::App& app, int argc, char** argv);

// The program's name for messages: argv[0]'s last component.
const char* program_name(const char* argv0);

// Prints "PROGRAM: FLAG VALUE: REASON" on stderr and returns kUsage: for the
// checks only a loaded file can make (a situation of the bench file).
int refuse(const char* program, const char* flag, const std::string& value,
           const std::string& reason);

}  // namespace mrm::cli

// As CLI11_PARSE, with this layer's exit status and messages.
#define MRM_CLI_PARSE(app, argc, argv)                                \
  do {                                                                \
    const int mrm_cli_rc_ = ::mrm::cli::parse((app), (argc), (argv)); \
    if (mrm_cli_rc_ != ::mrm::cli::kGoOn) return mrm_cli_rc_;         \
  } while (false)
