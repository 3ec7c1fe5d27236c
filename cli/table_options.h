// SPDX-License-Identifier: Apache-2.0
// Command-line options for rows of a parameter table (param_table.h's
// ParamInfo: name, unit, range, doc, get/set), so a program's flags for
// table parameters take their range, unit and default from the table (each
// fact once). Header-only: it needs the row type, not the table's library.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>

namespace mrm::cli {

// One option per {flag, table key}: --<prefix><flag> sets that row of *obj.
template <typename Row, typename Struct, size_t N>
void add_table_options(CLI::App* app, const Row* table, size_t count, Struct* obj,
                       const std::string& prefix, const char* const (&flags)[N][2]) {
  for (size_t f = 0; f < N; ++f) {
    const std::string flag = prefix + flags[f][0];
    const char* key = flags[f][1];
    for (size_t r = 0; r < count; ++r) {
      const Row* row = &table[r];
      if (std::strcmp(row->name, key) != 0) continue;
      char range[96], value[32];
      std::snprintf(range, sizeof range, " [%s, %g..%g]", row->unit, row->min, row->max);
      std::snprintf(value, sizeof value, "%g", row->get(*obj));
      app->add_option_function<double>(
             "--" + flag, [obj, row](double v) { row->set(*obj, v); },
             std::string(row->doc) + range)
          ->default_str(value)
          ->check(CLI::Range(row->min, row->max));
    }
  }
}

}  // namespace mrm::cli
