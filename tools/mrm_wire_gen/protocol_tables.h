// SPDX-License-Identifier: Apache-2.0
// Writes PROTOCOL.md's generated tables from the wire table: the frame
// overview, one signal table per frame, and the fault codes with their EMCY.
// PROTOCOL.md marks each block `<!-- wire-table: KEY -->` ... `<!-- /wire-table -->`.
#pragma once

#include <map>
#include <string>

namespace mrm::wire_gen {

// KEY -> the block's markdown: "frames", "faults", and each message's name.
std::map<std::string, std::string> protocol_tables();

// Replaces every marked block of `doc` with its table. Returns false, with
// *error naming the key or the line, when a marker has no table, a block is
// not closed, or a table has no marker.
bool splice_tables(const std::string& doc, const std::map<std::string, std::string>& tables,
                   std::string* out, std::string* error);

}  // namespace mrm::wire_gen
