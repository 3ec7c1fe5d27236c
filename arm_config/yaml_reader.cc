// SPDX-License-Identifier: Apache-2.0
#include "arm_config/yaml_reader.h"

#include <cstdlib>
#include <map>

namespace mrm::config {

void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw LoadError{file + ": " + key + ": " + what};
}

std::string where(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

// text must outlive the call: strtod's end pointer points into it.
bool whole_number(const std::string& text, double* v) {
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(*v);
}

double number(const std::string& file, const std::string& key, const YAML::Node& n) {
  if (!n.IsScalar()) fail(file, key, "expected a number" + where(n));
  const std::string s = n.Scalar();
  double v = 0.0;
  if (whole_number(s, &v)) return v;
  const std::string bad = "cannot read '" + s + "' as a number" + where(n);
  // [a*]pi[/b]
  double a = 1.0, b = 1.0;
  std::string rest = s;
  if (!rest.empty() && rest[0] == '-') {
    a = -1.0;
    rest = rest.substr(1);
  }
  const size_t star = rest.find('*');
  if (star != std::string::npos) {
    double factor = 0.0;
    if (!whole_number(rest.substr(0, star), &factor)) fail(file, key, bad);
    a *= factor;
    rest = rest.substr(star + 1);
  }
  const size_t slash = rest.find('/');
  const std::string head = rest.substr(0, slash);
  if (slash != std::string::npos) {
    if (!whole_number(rest.substr(slash + 1), &b) || b == 0.0) fail(file, key, bad);
  }
  if (head != "pi") fail(file, key, bad);
  return a * M_PI / b;
}

namespace {

// yaml-cpp keeps a repeated key's first value and says nothing: a second
// `period_s:` further down a file would be silently ignored. Refused here,
// with both lines, in every map of the document.
void refuse_duplicate_keys(const std::string& path, const YAML::Node& n) {
  if (n.IsSequence()) {
    for (const YAML::Node& item : n) refuse_duplicate_keys(path, item);
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : n) {
    if (kv.first.IsScalar()) {
      const int line = kv.first.Mark().line + 1;
      const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), line);
      if (!fresh) {
        throw LoadError{path + ": line " + std::to_string(line) + ": duplicate key '" +
                        kv.first.Scalar() + "' (first at line " + std::to_string(it->second) + ")"};
      }
    }
    refuse_duplicate_keys(path, kv.second);
  }
}

}  // namespace

YAML::Node load_file(const std::string& path) {
  try {
    YAML::Node doc = YAML::LoadFile(path);
    refuse_duplicate_keys(path, doc);
    return doc;
  } catch (const YAML::BadFile&) {
    throw LoadError{path + ": cannot open file"};
  } catch (const YAML::Exception& e) {
    throw LoadError{path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

MapReader::MapReader(std::string file, std::string path, const YAML::Node& node)
    : file_(std::move(file)), path_(std::move(path)), node_(node) {
  if (!node.IsMap()) fail(file_, path_, "expected a map of keys" + where(node));
}

const YAML::Node MapReader::get(const std::string& key) {
  seen_.insert(key);
  const YAML::Node v = node_[key];
  if (!v) fail(file_, path_, "missing key '" + key + "'" + where(node_));
  return v;
}

double MapReader::num(const std::string& key, double lo, double hi, const char* unit) {
  const double v = number(file_, key_path(key), get(key));
  require_range(key, v, lo, hi, unit);
  return v;
}

void MapReader::require_range(const std::string& key, double v, double lo, double hi,
                              const char* unit) const {
  if (v >= lo && v <= hi) return;
  std::ostringstream os;
  os << v << " is out of range [" << lo << ", " << hi << "] " << unit << where(node_[key]);
  fail(file_, key_path(key), os.str());
}

std::string MapReader::str(const std::string& key) {
  const YAML::Node v = get(key);
  if (!v.IsScalar()) fail(file_, key_path(key), "expected a string" + where(v));
  return v.Scalar();
}

void MapReader::done() {
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (!seen_.count(k)) fail(file_, key_path(k), "unknown key" + where(kv.first));
  }
}

void require_whole(const std::string& file, const std::string& key, double v) {
  if (std::floor(v) != v) fail(file, key, "expected a whole number");
}

}  // namespace mrm::config
