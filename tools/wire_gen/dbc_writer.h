// Writes the DBC of the joint bus (config/mrm.dbc) from the wire table.
#pragma once

#include <string>

namespace mrm::wire_gen {

// Joints 1..kDbcNodes are written out; the pattern continues to node 63.
constexpr int kDbcNodes = 6;

std::string dbc_text();

}  // namespace mrm::wire_gen
