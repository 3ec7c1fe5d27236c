// SPDX-License-Identifier: Apache-2.0
// A list of family members with the reason each is listed (for example
// config/family/open_members.txt: the members that fail a claim an open issue
// has not met yet), one a line:
//   member  # why
// member is a bench's name (its file's stem in the --family folder). Used by
// `mrm-lab sweep --exclude-file` (sweep the family without them) and
// `--only-file` (sweep only them).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace mrm::lab {

using MemberList = std::map<std::string, std::string>;  // member -> why

// Reads path. Blank lines and lines starting with # are skipped. False with
// *error naming the file and line on a malformed line (no reason, more than
// one word before #), a member listed twice, or one not in `members`.
bool load_member_list(const std::string& flag, const std::string& path,
                      const std::vector<std::string>& members, MemberList* out, std::string* error);

}  // namespace mrm::lab
