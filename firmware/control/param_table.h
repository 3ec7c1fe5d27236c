// A parameter is declared once, in an X-macro list, with its unit, range and
// documentation. The struct, the loader (tools/common/config_loader), the
// validation, the telemetry header and the generated docs (`mrm-lab params`)
// all expand the same list, so they cannot drift apart.
#pragma once

#include <cstddef>

namespace mrm::control {

template <typename Struct>
struct ParamInfo {
  const char* name;  // key in the config file (unit in the name where it has one)
  const char* unit;  // SI unit, "1" for dimensionless
  double min;        // inclusive
  double max;        // inclusive
  double Struct::*member;
  const char* doc;
};

}  // namespace mrm::control

// Expands one X(name, default, min, max, unit, doc) entry into a member.
#define MRM_PARAM_MEMBER(name, def, lo, hi, unit, doc) double name = def;
// Expands one entry into a ParamInfo row of table type T.
#define MRM_PARAM_INFO(name, def, lo, hi, unit, doc) {#name, unit, lo, hi, &T::name, doc},
// Defines `const ParamInfo<Struct>* fn(size_t* count) noexcept`, returning the
// table of the X-macro list LIST (one row per entry, in declaration order).
#define MRM_DEFINE_PARAM_TABLE(fn, Struct, LIST)                                     \
  const ::mrm::control::ParamInfo<Struct>* fn(size_t* count) noexcept {              \
    using T = Struct;                                                                \
    static constexpr ::mrm::control::ParamInfo<T> kTable[] = {LIST(MRM_PARAM_INFO)}; \
    *count = sizeof(kTable) / sizeof(kTable[0]);                                     \
    return kTable;                                                                   \
  }
