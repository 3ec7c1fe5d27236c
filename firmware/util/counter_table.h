// SPDX-License-Identifier: Apache-2.0
// Counters declared once, as a table: X(name, label, kind, "meaning") per
// row. The table makes its struct's uint64_t fields (MRM_COUNTER_FIELD) and
// a for_each_counter(const Struct&, f) beside it (MRM_COUNTER_VISIT) that
// calls f(const CounterInfo&, uint64_t) row by row, in the table's order.
// The processes' JSON stats (key: the name), their printouts (the label)
// and the lists of anomaly counters iterate that instead of naming fields.
// Header-only, no heap: the firmware's structs use it too.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mrm {

enum class CounterKind : uint8_t {
  kCount,    // work done (cycles, frames sent): any value is fine
  kAnomaly,  // something a clean lock-step run never has: a nonzero count is warned of
  kCause,    // one cause of the rejections counted by the row before it: printed in that
             // row's parentheses, and an anomaly through it, not by itself
};

struct CounterInfo {
  const char* name;   // the field, and the key of the process's JSON stats
  const char* label;  // the word in the process's printout; nullptr: not printed
  CounterKind kind;
  const char* meaning;
};

// The label if the row has one, else its name.
constexpr const char* display_name(const CounterInfo& k) noexcept {
  return k.label != nullptr ? k.label : k.name;
}

constexpr bool same_counter_name(const char* a, const char* b) noexcept {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

// The row of this name in a table's rows (kModuleCounterRows, ...), nullptr
// if none: a consumer that picks rows by name checks them at compile time.
template <size_t N>
constexpr const CounterInfo* find_counter(const CounterInfo (&rows)[N], const char* name) noexcept {
  for (const CounterInfo& k : rows) {
    if (same_counter_name(k.name, name)) return &k;
  }
  return nullptr;
}

// The value of the row of this name (0 if none).
template <typename Counters>
constexpr uint64_t counter_value(const Counters& c, const char* name) noexcept {
  uint64_t value = 0;
  for_each_counter(c, [&](const CounterInfo& k, uint64_t v) {
    if (same_counter_name(k.name, name)) value = v;
  });
  return value;
}

}  // namespace mrm

// The table's expanders. MRM_COUNTER_VISIT expects the counters `c` and the
// visitor `f` in scope (the for_each_counter it is expanded in).
#define MRM_COUNTER_FIELD(name, label, kind, meaning) uint64_t name = 0;
#define MRM_COUNTER_ROW(name, label, kind, meaning) \
  ::mrm::CounterInfo{#name, label, ::mrm::CounterKind::kind, meaning},
#define MRM_COUNTER_VISIT(name, label, kind, meaning) \
  f(::mrm::CounterInfo{#name, label, ::mrm::CounterKind::kind, meaning}, c.name);
