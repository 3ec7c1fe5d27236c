// SPDX-License-Identifier: Apache-2.0
#include "cli/args.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cli/paths.h"

namespace mrm::cli {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string with_unit(double v, const char* unit) { return *unit ? num(v) + " " + unit : num(v); }

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

// A validator whose message is "VALUE: REASON" (CLI11 puts the flag first).
CLI::Validator checker(std::function<std::string(const std::string&)> problem,
                       const std::string& desc) {
  return CLI::Validator(
      [problem](std::string& v) {
        const std::string p = problem(v);
        return p.empty() ? p : in_quotes(v) + " " + p;
      },
      desc);
}

}  // namespace

std::string describe(const Range& r) {
  std::string s = (r.above_min ? "(" : "[") + num(r.min) + ", " + num(r.max) + "]";
  if (*r.unit) s += std::string(" ") + r.unit;
  return s;
}

std::string number_problem(const std::string& text, const Range& r, bool integral) {
  if (text.empty()) return "is not a number";
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  double v = 0;
  if (integral) {
    const long long i = std::strtoll(begin, &end, 10);
    if (end == begin || *end != '\0') return "is not a whole number";
    if (errno == ERANGE) return "is far outside " + describe(r);
    v = static_cast<double>(i);
  } else {
    v = std::strtod(begin, &end);
    if (end == begin || *end != '\0') return "is not a number";
    if (std::isnan(v)) return "is not a number (NaN)";
    if (!std::isfinite(v) || errno == ERANGE) return "is not a finite number in " + describe(r);
  }
  std::string why = *r.why ? std::string(" (") + r.why + ")" : std::string();
  if (v > r.max) return "is above the maximum " + with_unit(r.max, r.unit) + why;
  if (v < r.min || (r.above_min && v == r.min)) {
    return std::string(r.above_min ? "must be above " : "is below the minimum ") +
           with_unit(r.min, r.unit);
  }
  return "";
}

CLI::Validator number_in(const Range& r, bool integral) {
  std::string desc = describe(r);
  if (*r.why) desc += std::string(", ") + r.why;
  return checker([r, integral](const std::string& v) { return number_problem(v, r, integral); },
                 desc);
}

std::string choice_problem(const std::string& value, const std::vector<std::string>& choices) {
  for (const std::string& c : choices) {
    if (c == value) return "";
  }
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  return "is not one of " + list;
}

CLI::Validator one_of(const std::vector<std::string>& choices) {
  std::string desc;
  for (const std::string& c : choices) desc += (desc.empty() ? "" : "|") + c;
  return checker([choices](const std::string& v) { return choice_problem(v, choices); }, desc);
}

CLI::Validator output_file() { return checker(output_file_problem, "FILE (written)"); }
CLI::Validator output_folder() { return checker(output_folder_problem, "DIR (written)"); }
CLI::Validator input_file(bool stdin_dash) {
  return checker(
      [stdin_dash](const std::string& v) {
        return stdin_dash && v == "-" ? std::string() : input_file_problem(v);
      },
      stdin_dash ? "FILE or -" : "FILE");
}

}  // namespace mrm::cli
