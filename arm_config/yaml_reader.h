// SPDX-License-Identifier: Apache-2.0
// Reading a configuration file strictly: every key required unless asked for
// as optional, unknown keys are errors, numbers range-checked against their
// declaration table, and every error names the file, the key path and the
// line. For the loaders only (throws LoadError, allocates): never on a
// real-time path.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "firmware/control/param_table.h"
#include "firmware/util/named_enum.h"

namespace mrm::config {

// Thrown inside a loader only, turned into its returned message at the top.
struct LoadError {
  std::string message;
};

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what);

// " (line N)" for a node that has a position, else "".
std::string where(const YAML::Node& n);

// True when the whole of text is a finite number, put in *v.
bool whole_number(const std::string& text, double* v);

// A number, or "pi", "pi/20", "2*pi", "2*pi/3" for readability of Table 2.
double number(const std::string& file, const std::string& key, const YAML::Node& n);

YAML::Node load_file(const std::string& path);

// Reads a map's keys against a list of expected ones: each required, no others.
class MapReader {
 public:
  MapReader(std::string file, std::string path, const YAML::Node& node);
  const YAML::Node get(const std::string& key);
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  double num(const std::string& key, double lo, double hi, const char* unit);
  // An error naming `key` and its line unless lo <= v <= hi: for a bound one
  // key sets for another (end_s after start_s), checked after both are read.
  void require_range(const std::string& key, double v, double lo, double hi,
                     const char* unit) const;
  std::string str(const std::string& key);
  // A key another reader owns (the bench's, read by the arm's loader): not
  // read here and not unknown.
  void skip(const std::string& key) { seen_.insert(key); }
  // Call after reading: any key not asked for is unknown.
  void done();
  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_, path_;
  YAML::Node node_;
  std::set<std::string> seen_;
};

// The value of one declared parameter: a number in its range, or for an enum
// setting one of its choices by name (or by index, as older files have it).
template <typename T>
double param_value(const std::string& file, const std::string& key, const YAML::Node& n,
                   const control::ParamInfo<T>& info) {
  const control::ParamChoices& c = info.choices;
  if (c.names) {
    std::string list;
    for (size_t i = 0; i < c.count; ++i) list += (i ? ", " : "") + std::string(c.names[i]);
    if (!n.IsScalar()) fail(file, key, "expected one of " + list + where(n));
    for (size_t i = 0; i < c.count; ++i) {
      if (n.Scalar() == c.names[i]) return static_cast<double>(i);
    }
    double v = 0.0;
    if (whole_number(n.Scalar(), &v) && v >= 0 && v < static_cast<double>(c.count)) return v;
    fail(file, key, "'" + n.Scalar() + "' is not one of " + list + where(n));
  }
  const double v = number(file, key, n);
  if (v < info.min || v > info.max) {
    std::ostringstream os;
    os << v << " is out of range [" << info.min << ", " << info.max << "] " << info.unit
       << where(n);
    fail(file, key, os.str());
  }
  return v;
}

// One declared entry from a map, into *out. A member that cannot hold the
// value (a count or an index given as 2.5) is an error, not truncated.
template <typename T>
void read_entry(MapReader& m, const control::ParamInfo<T>& info, T* out) {
  const std::string key = m.key_path(info.name);
  const double v = param_value(m.file(), key, m.get(info.name), info);
  info.set(*out, v);
  if (info.get(*out) != v) fail(m.file(), key, "expected a whole number");
}

// Every entry of a declared parameter table from a map: all required. The
// map may hold other keys (read by the caller before its done()).
template <typename T>
void read_entries(MapReader& m, const control::ParamInfo<T>* table, size_t count, T* out) {
  for (size_t i = 0; i < count; ++i) read_entry(m, table[i], out);
}
template <typename T>
void read_entries(MapReader& m, const control::ParamInfo<T>* (*table_of)(size_t*) noexcept,
                  T* out) {
  size_t n = 0;
  const control::ParamInfo<T>* t = table_of(&n);
  read_entries(m, t, n, out);
}

// A map that holds exactly one declared table.
template <typename T>
void read_table(MapReader m, const control::ParamInfo<T>* (*table_of)(size_t*) noexcept, T* out) {
  read_entries(m, table_of, out);
  m.done();
}

// One of an MRM_NAMED_ENUM's names, as the enum (a setting read by hand:
// optional ones such as joints[].axis).
template <typename Enum>
Enum read_enum(MapReader& m, const std::string& key) {
  const std::string v = m.str(key);
  Enum e{};
  if (parse_enum(v.c_str(), &e)) return e;
  const EnumNames c = enum_names(Enum{});
  std::string list;
  for (size_t i = 0; i < c.count; ++i) list += (i ? ", " : "") + std::string(c.names[i]);
  fail(m.file(), m.key_path(key), "'" + v + "' is not one of " + list);
}

// A value read through a table that must be a whole number (a count, an index).
void require_whole(const std::string& file, const std::string& key, double v);

}  // namespace mrm::config
