// SPDX-License-Identifier: Apache-2.0
// A process's printout of its counters: " label=value" for every printed row
// (counter_table.h), the causes of a rejection count in parentheses after
// it: " rejected=3 (crc=1 len=2)". A fixed buffer, no heap; a line longer
// than it is cut, never overrun.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "firmware/util/counter_table.h"

namespace mrm {

class CounterLine {
 public:
  // One row as the table gives it; a row without a label is not printed.
  void add(const CounterInfo& k, uint64_t v) noexcept {
    if (k.label == nullptr) return;
    const bool cause = k.kind == CounterKind::kCause;
    if (cause && !in_causes_) {
      append(" (");
    } else {
      if (!cause && in_causes_) append(")");
      append(" ");
    }
    in_causes_ = cause;
    put(k.label, v);
  }
  // A value under a label of the caller's.
  void add(const char* label, uint64_t v) noexcept {
    close_causes();
    append(" ");
    put(label, v);
  }
  // Every row of a table that has for_each_counter.
  template <typename Counters>
  void add_all(const Counters& c) noexcept {
    for_each_counter(c, [this](const CounterInfo& k, uint64_t v) { add(k, v); });
  }
  // The line so far, an open parenthesis closed.
  const char* c_str() noexcept {
    close_causes();
    return buf_;
  }

 private:
  void close_causes() noexcept {
    if (in_causes_) append(")");
    in_causes_ = false;
  }
  void append(const char* s) noexcept {
    while (*s != '\0' && len_ + 1 < sizeof buf_) buf_[len_++] = *s++;
    buf_[len_] = '\0';
  }
  void put(const char* label, uint64_t v) noexcept {
    char num[24];
    std::snprintf(num, sizeof num, "=%llu", static_cast<unsigned long long>(v));
    append(label);
    append(num);
  }

  char buf_[768] = {};
  size_t len_ = 0;
  bool in_causes_ = false;
};

}  // namespace mrm
