// SPDX-License-Identifier: Apache-2.0
// The value tables of wire_values.h as data, for the generators (not for the
// real-time path): each signal's Values tag -> its (value, name, meaning) rows.
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/protocol/wire_table.h"

namespace mrm::wire_gen {

struct ValueRow {
  uint32_t value;
  const char* name;
  const char* meaning;
};

// The rows of a value table, in declaration order; empty for Values::kNone.
const std::vector<ValueRow>& value_rows(wire::Values v);

}  // namespace mrm::wire_gen
