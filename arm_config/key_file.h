// SPDX-License-Identifier: Apache-2.0
// The keys of an authenticated bus (firmware/auth), read from a key file
// named by path (bench file `bus.key_file`, or a program's --key-file): the
// key itself is never on a command line, and no message here prints one.
//
// Format: one line per node, `<node> <32 hex digits>` (node 0 is the
// master's key, 1..63 the joints'); blank lines and `#` comments. The
// master's file is the record of every node's key; a joint's file holds the
// master's and its own. The file must be a regular file of this user, with
// no permission for group or others (chmod 600), else it is refused.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "firmware/auth/session.h"

namespace mrm::arm {

using Key = std::array<uint8_t, auth::kKeyBytes>;
using KeyRecord = std::map<int, Key>;  // node -> key

// True and *out, or false and *error naming the file and what is wrong.
bool load_key_file(const std::string& path, KeyRecord* out, std::string* error);

// A joint's keys (the master's and its own) from a loaded file; false and
// *error when the file lacks one.
bool joint_keys(const KeyRecord& file, const std::string& path, int node, auth::Keys* out,
                std::string* error);

// The joint's file agrees with the master's record for this node (both
// keys); false and *error naming both files and the node otherwise.
bool matches_record(const KeyRecord& joint, const std::string& joint_path, const KeyRecord& record,
                    const std::string& record_path, int node, std::string* error);

// Provisions a joint's own file (the master's key and node's) from the
// master's record, created owner-only; false and *error otherwise.
bool write_joint_key_file(const std::string& path, const KeyRecord& record, int node,
                          std::string* error);

}  // namespace mrm::arm
