// SPDX-License-Identifier: Apache-2.0
#include "sweep/member_list.h"

#include <algorithm>
#include <sstream>

#include "sweep/listed_lines.h"

namespace mrm::lab {

bool load_member_list(const std::string& flag, const std::string& path,
                      const std::vector<std::string>& members, MemberList* out,
                      std::string* error) {
  std::vector<ListedLine> lines;
  if (!read_listed_lines(flag, path, &lines, error)) return false;
  for (const ListedLine& l : lines) {
    const std::string where = flag + " " + l.where;
    std::istringstream body(l.body);
    std::string member, extra;
    body >> member;
    const std::string& why = l.reason;
    if (body >> extra) {
      *error = where + "expected 'member  # why', one member a line";
      return false;
    }
    const size_t start = why.find_first_not_of(" \t");
    if (start == std::string::npos) {
      *error = where + member + ": a listed member needs its reason after #";
      return false;
    }
    if (std::find(members.begin(), members.end(), member) == members.end()) {
      *error = where + "'" + member + "' is not a member of the family";
      return false;
    }
    if (!out->emplace(member, why.substr(start)).second) {
      *error = where + member + " listed twice";
      return false;
    }
  }
  return true;
}

}  // namespace mrm::lab
