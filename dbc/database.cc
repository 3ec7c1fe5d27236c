// SPDX-License-Identifier: Apache-2.0
// The lookups of dbc.h's model.
#include "dbc/dbc.h"

#include <cstdlib>

namespace mrm {
namespace dbc {

const Signal* Message::signal(std::string_view n) const {
  for (const Signal& s : signals) {
    if (s.name == n) return &s;
  }
  return nullptr;
}

const Signal* Message::multiplexer() const {
  for (const Signal& s : signals) {
    if (s.is_multiplexer) return &s;
  }
  return nullptr;
}

uint32_t Message::cycle_time_ms() const {
  auto it = attributes.find("GenMsgCycleTime");
  return it == attributes.end()
             ? 0
             : static_cast<uint32_t>(std::strtoul(it->second.c_str(), nullptr, 10));
}

const Message* Database::message(uint32_t id, bool extended) const {
  for (const Message& m : messages) {
    if (m.id == id && m.extended == extended) return &m;
  }
  return nullptr;
}

const Message* Database::message(std::string_view name) const {
  for (const Message& m : messages) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

}  // namespace dbc
}  // namespace mrm
