// SPDX-License-Identifier: Apache-2.0
// The hand-kept list files of the family check (known_failures.h,
// member_list.h): one entry a line, its reason after #; blank lines and lines
// that are only a comment say nothing.
#pragma once

#include <string>
#include <vector>

namespace mrm::lab {

struct ListedLine {
  int number = 0;
  std::string where;   // "path:number: ", for messages
  std::string body;    // before the #
  std::string reason;  // after the # (empty: none)
};

// The lines of path that say something. False with *error ("flag path:
// cannot read") when it cannot be read.
bool read_listed_lines(const std::string& flag, const std::string& path,
                       std::vector<ListedLine>* out, std::string* error);

}  // namespace mrm::lab
