// SPDX-License-Identifier: Apache-2.0
// A parameter is declared once, in an X-macro list, with its unit, range and
// documentation. The struct, the loader (arm_config/arm_loader), the
// validation, the telemetry header and the generated docs (`mrm-lab params`)
// all expand the same list, so they cannot drift apart.
//
// A list takes two macros: X(name, default, min, max, unit, doc) for a number
// (a double member) and E(name, Enum, default, doc) for a setting that is one
// of a few choices (an `Enum` member; `default` is one of its enumerators).
// An Enum is declared with MRM_PARAM_ENUM(Enum, LIST), LIST(C) listing
// C(enumerator, "name in the config file"). Tools read and write every row
// through get/set as a double (an enum as its index), so one loop serves both.
#pragma once

#include <cstddef>
#include <type_traits>

#include "firmware/util/named_enum.h"

namespace mrm::control {

// The names of an enum setting's choices, in enumerator order (index = value).
using ParamChoices = ::mrm::EnumNames;

template <typename Struct>
struct ParamInfo {
  const char* name;  // key in the config file (unit in the name where it has one)
  const char* unit;  // SI unit, "1" for dimensionless
  double min;        // inclusive (a choice: 0)
  double max;        // inclusive (a choice: count - 1)
  double (*get)(const Struct&) noexcept;
  void (*set)(Struct&, double) noexcept;  // a choice: its index
  const char* doc;
  ParamChoices choices;
};

// What a pointer to member names: its struct and its value type.
template <auto M>
struct MemberOf;
template <typename S, typename V, V S::*M>
struct MemberOf<M> {
  using Struct = S;
  using Value = V;
};

template <auto M>
double get_param(const typename MemberOf<M>::Struct& s) noexcept {
  using V = typename MemberOf<M>::Value;
  if constexpr (std::is_enum_v<V>) {
    return static_cast<double>(static_cast<std::underlying_type_t<V>>(s.*M));
  } else {
    return s.*M;
  }
}
template <auto M>
void set_param(typename MemberOf<M>::Struct& s, double v) noexcept {
  using V = typename MemberOf<M>::Value;
  if constexpr (std::is_enum_v<V>) {
    // Out of the underlying type (or NaN) becomes its largest value: never a
    // valid choice, so the range check that follows every load refuses it.
    using U = std::underlying_type_t<V>;
    constexpr U kInvalid = static_cast<U>(~U{0});
    s.*M = static_cast<V>((v >= 0.0 && v < static_cast<double>(kInvalid)) ? static_cast<U>(v)
                                                                          : kInvalid);
  } else {
    s.*M = v;
  }
}

}  // namespace mrm::control

// An enum setting is an MRM_NAMED_ENUM (firmware/util/named_enum.h).
#define MRM_PARAM_ENUM MRM_NAMED_ENUM

// Expands one X(name, default, min, max, unit, doc) entry into a member.
#define MRM_PARAM_MEMBER(name, def, lo, hi, unit, doc) double name = def;
// Expands one E(name, Enum, default, doc) entry into a member.
#define MRM_PARAM_ENUM_MEMBER(name, Enum, def, doc) Enum name = Enum::def;
// Expands one entry into a ParamInfo row of table type T.
#define MRM_PARAM_INFO(name, def, lo, hi, unit, doc) \
  {                                                  \
      #name,                                         \
      unit,                                          \
      lo,                                            \
      hi,                                            \
      &::mrm::control::get_param<&T::name>,          \
      &::mrm::control::set_param<&T::name>,          \
      doc,                                           \
      {}},
#define MRM_PARAM_ENUM_INFO(name, Enum, def, doc)     \
  {#name,                                             \
   "1",                                               \
   0.0,                                               \
   static_cast<double>(enum_names(Enum{}).count - 1), \
   &::mrm::control::get_param<&T::name>,              \
   &::mrm::control::set_param<&T::name>,              \
   doc,                                               \
   enum_names(Enum{})},
// Defines `const ParamInfo<Struct>* fn(size_t* count) noexcept`, returning the
// table of the X-macro list LIST (one row per entry, in declaration order).
#define MRM_DEFINE_PARAM_TABLE(fn, Struct, LIST)                        \
  const ::mrm::control::ParamInfo<Struct>* fn(size_t* count) noexcept { \
    using T = Struct;                                                   \
    static constexpr ::mrm::control::ParamInfo<T> kTable[] = {          \
        LIST(MRM_PARAM_INFO, MRM_PARAM_ENUM_INFO)};                     \
    *count = sizeof(kTable) / sizeof(kTable[0]);                        \
    return kTable;                                                      \
  }
// The members of a list's struct.
#define MRM_PARAM_MEMBERS(LIST) LIST(MRM_PARAM_MEMBER, MRM_PARAM_ENUM_MEMBER)
