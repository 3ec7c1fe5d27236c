// SPDX-License-Identifier: Apache-2.0
// An enum declared with its names once: MRM_NAMED_ENUM(Enum, LIST), LIST(C)
// listing C(enumerator, "name"), declares `enum class Enum : unsigned char`,
// `enum_names(Enum)` (found by argument-dependent lookup) and
// `to_string(Enum)` ("unknown" out of range); parse_enum reads a name back.
// Header-only, no heap: the firmware and the MCU build use it.
#pragma once

#include <cstddef>
#include <cstring>

namespace mrm {

struct EnumNames {
  const char* const* names = nullptr;  // nullptr: not an enum
  size_t count = 0;
};

// The enumerator named `text`; false (and *out untouched) when none is.
template <typename Enum>
bool parse_enum(const char* text, Enum* out) noexcept {
  const EnumNames c = enum_names(Enum{});
  for (size_t i = 0; i < c.count; ++i) {
    if (std::strcmp(text, c.names[i]) == 0) {
      *out = static_cast<Enum>(i);
      return true;
    }
  }
  return false;
}

}  // namespace mrm

#define MRM_NAMED_ENUM_VALUE(e, text) e,
#define MRM_NAMED_ENUM_NAME(e, text) text,
#define MRM_NAMED_ENUM(Enum, LIST)                                                     \
  enum class Enum : unsigned char { LIST(MRM_NAMED_ENUM_VALUE) };                      \
  inline constexpr const char* const k##Enum##Names[] = {LIST(MRM_NAMED_ENUM_NAME)};   \
  [[maybe_unused]] constexpr ::mrm::EnumNames enum_names(Enum) noexcept {              \
    return {k##Enum##Names, sizeof(k##Enum##Names) / sizeof(k##Enum##Names[0])};       \
  }                                                                                    \
  [[maybe_unused]] constexpr const char* to_string(Enum e) noexcept {                  \
    return static_cast<size_t>(e) < sizeof(k##Enum##Names) / sizeof(k##Enum##Names[0]) \
               ? k##Enum##Names[static_cast<size_t>(e)]                                \
               : "unknown";                                                            \
  }
