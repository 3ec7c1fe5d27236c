// SPDX-License-Identifier: Apache-2.0
#include "cli/parse.h"

#include <cstdio>
#include <cstring>
#include <string>

namespace mrm::cli {

namespace {

// An app that needs a subcommand and was given a word that is none: CLI11
// says only "A subcommand is required"; this names the word and the choices.
bool unknown_subcommand(CLI::App& app, int argc, char** argv, const char* prog) {
  if (app.get_require_subcommand_min() == 0 || argc < 2 || argv[1][0] == '-') return false;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->check_name(argv[1])) return false;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  std::fprintf(stderr, "%s: '%s' is not a subcommand (%s; --help lists them)\n", prog, argv[1],
               names.c_str());
  return true;
}

}  // namespace

const char* program_name(const char* argv0) {
  const char* slash = std::strrchr(argv0, '/');
  return slash ? slash + 1 : argv0;
}

int refuse(const char* program, const char* flag, const std::string& value,
           const std::string& reason) {
  std::fprintf(stderr, "%s: %s '%s' %s\n", program, flag, value.c_str(), reason.c_str());
  return kUsage;
}

int parse(CLI::App& app, int argc, char** argv) {
  const char* prog = program_name(argc > 0 ? argv[0] : "?");
  if (unknown_subcommand(app, argc, argv, prog)) return kUsage;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s (--help for usage)\n", prog, e.what());
    return kUsage;
  }
  return kGoOn;
}

}  // namespace mrm::cli
