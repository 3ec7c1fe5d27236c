// SPDX-License-Identifier: Apache-2.0
#include "lab/selection.h"

#include <algorithm>

namespace mrm::lab {

std::vector<std::string> situation_order(const sim::BenchConfig& bench) {
  std::vector<std::string> ordered;
  for (const char* s : {"delighting", "sadness", "fusion"}) {
    if (bench.situations.count(s)) ordered.push_back(s);
  }
  for (const auto& kv : bench.situations) {
    if (std::find(ordered.begin(), ordered.end(), kv.first) == ordered.end()) {
      ordered.push_back(kv.first);
    }
  }
  return ordered;
}

std::vector<std::string> expand_all(const std::string& value, const std::vector<std::string>& all) {
  if (value == "all") return all;
  return {value};
}

bool parse_controllers(const std::string& value, std::vector<std::string>* names,
                       std::vector<control::ControllerKind>* kinds, std::string* error) {
  *names = expand_all(value, {"adrc", "baseline-sgn", "baseline-sat"});
  kinds->clear();
  for (const std::string& c : *names) {
    control::ControllerKind k;
    if (!control::parse_controller_kind(c.c_str(), &k)) {
      *error = "--controller " + c + ": expected adrc, baseline-sgn, baseline-sat or all";
      return false;
    }
    kinds->push_back(k);
  }
  return true;
}

}  // namespace mrm::lab
