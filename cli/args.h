// SPDX-License-Identifier: Apache-2.0
// Options with their checks declared beside the flag: a number with its
// finite physical range and unit, a choice among fixed names, a path that is
// checked (exists, writable, not a folder) before the program does any work.
// A value that fails is a CLI::ValidationError naming the flag, the value and
// the reason; cli::parse (parse.h) turns it into exit status 2.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace mrm::cli {

// A finite range [min, max] in `unit` ("s", "Hz", "KiB", "" for a count);
// above_min: the minimum itself is refused (a duration > 0). `why` says in a
// few words where the maximum comes from ("every cycle is kept in memory");
// it is printed with the refusal and in --help.
struct Range {
  double min;
  double max;
  const char* unit = "";
  bool above_min = false;
  const char* why = "";
};

// The problem with `text` as a value in `r` ("" when it is fine); integral:
// whole numbers only. Shared by the validators and the tests.
std::string number_problem(const std::string& text, const Range& r, bool integral);

// "[0, 3600] s": the range as --help prints it.
std::string describe(const Range& r);

// The validator of a number in `r`.
CLI::Validator number_in(const Range& r, bool integral);

// Whole numbers only: an integral type, or a list of one (a repeatable flag).
template <typename T>
struct Whole : std::is_integral<T> {};
template <typename T>
struct Whole<std::vector<T>> : std::is_integral<T> {};

// A number option (double, int, uint32_t, size_t, a vector of them) refused
// outside `r`.
template <typename T>
CLI::Option* add_number(CLI::App* app, const std::string& name, T* value, const Range& r,
                        const std::string& help) {
  return app->add_option(name, *value, help)->check(number_in(r, Whole<T>::value));
}

// One of `choices`; anything else is refused with the list.
CLI::Validator one_of(const std::vector<std::string>& choices);
std::string choice_problem(const std::string& value, const std::vector<std::string>& choices);

template <typename T>
CLI::Option* add_choice(CLI::App* app, const std::string& name, T* value,
                        const std::vector<std::string>& choices, const std::string& help) {
  return app->add_option(name, *value, help)->check(one_of(choices));
}

// Paths (paths.h has the checks themselves).
CLI::Validator output_file();                // a file this process can create or replace
CLI::Validator output_folder();              // a folder that exists or can be made, writable
CLI::Validator input_file(bool stdin_dash);  // a readable regular file ("-": stdin)

}  // namespace mrm::cli
