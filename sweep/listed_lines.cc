// SPDX-License-Identifier: Apache-2.0
#include "sweep/listed_lines.h"

#include <fstream>

namespace mrm::lab {

bool read_listed_lines(const std::string& flag, const std::string& path,
                       std::vector<ListedLine>* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = flag + " " + path + ": cannot read";
    return false;
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t hash = line.find('#');
    ListedLine l;
    l.number = n;
    l.where = path + ":" + std::to_string(n) + ": ";
    l.body = line.substr(0, hash);
    l.reason = hash == std::string::npos ? "" : line.substr(hash + 1);
    if (l.body.find_first_not_of(" \t") != std::string::npos) out->push_back(std::move(l));
  }
  return true;
}

}  // namespace mrm::lab
