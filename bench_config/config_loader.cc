#include "bench_config/config_loader.h"

#include <cstdio>
#include <cstring>
#include <mutex>
#include <utility>
#include <vector>
#include "arm_config/config_search.h"

#include "loop_analysis/closed_loop_model.h"

#include "firmware/control/joint_params_check.h"
#include "firmware/module/safety_params.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

namespace mrm::config {

namespace {

namespace fs = std::filesystem;
using control::JointControlParams;
using control::ParamInfo;

// A load error carries its own message; thrown only inside the loader (never
// on a real-time path) and turned into the returned string at the top.
struct LoadError {
  std::string message;
};

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw LoadError{file + ": " + key + ": " + what};
}

std::string where(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

// True when the whole of text is a finite number, put in *v. text must
// outlive the call: strtod's end pointer points into it.
bool whole_number(const std::string& text, double* v) {
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(*v);
}

// A number, or "pi", "pi/20", "2*pi", "2*pi/3" for readability of Table 2.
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

// Reads a map's keys against a list of expected ones: each required, no others.
class MapReader {
 public:
  MapReader(std::string file, std::string path, const YAML::Node& node)
      : file_(std::move(file)), path_(std::move(path)), node_(node) {
    if (!node.IsMap()) fail(file_, path_, "expected a map of keys" + where(node));
  }
  const YAML::Node get(const std::string& key) {
    seen_.insert(key);
    const YAML::Node v = node_[key];
    if (!v) fail(file_, path_, "missing key '" + key + "'" + where(node_));
    return v;
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  double num(const std::string& key, double lo, double hi, const char* unit) {
    const double v = number(file_, key_path(key), get(key));
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << v << " is out of range [" << lo << ", " << hi << "] " << unit << where(node_[key]);
      fail(file_, key_path(key), os.str());
    }
    return v;
  }
  std::string str(const std::string& key) {
    const YAML::Node v = get(key);
    if (!v.IsScalar()) fail(file_, key_path(key), "expected a string" + where(v));
    return v.Scalar();
  }
  // Call after reading: any key not asked for is unknown.
  void done() {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!seen_.count(k)) fail(file_, key_path(k), "unknown key" + where(kv.first));
    }
  }
  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_, path_;
  YAML::Node node_;
  std::set<std::string> seen_;
};

YAML::Node load_file(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw LoadError{path + ": cannot open file"};
  } catch (const YAML::Exception& e) {
    throw LoadError{path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

// The value of one declared parameter: a number in its range, or for an enum
// setting one of its choices by name (or by index, as older files have it).
template <typename T>
double param_value(const std::string& file, const std::string& key, const YAML::Node& n,
                   const ParamInfo<T>& info) {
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

const ParamInfo<JointControlParams>* find_param(const std::string& name) {
  size_t n = 0;
  const ParamInfo<JointControlParams>* t = control::joint_control_param_table(&n);
  for (size_t i = 0; i < n; ++i) {
    if (name == t[i].name) return &t[i];
  }
  return nullptr;
}

// Assigns controller parameters from a map; each key at most once across all
// sources (`origin` remembers where each came from).
void read_control_keys(const std::string& file, const std::string& path, const YAML::Node& node,
                       JointControlParams* p, std::map<std::string, std::string>* origin) {
  if (!node.IsMap()) fail(file, path, "expected a map of controller parameters" + where(node));
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string kp = path + "." + key;
    const ParamInfo<JointControlParams>* info = find_param(key);
    if (!info) fail(file, kp, "unknown controller parameter" + where(kv.first));
    if (origin->count(key)) fail(file, kp, "already set in " + (*origin)[key]);
    info->set(*p, param_value(file, kp, kv.second, *info));
    (*origin)[key] = file + " " + kp;
  }
}

// Every entry of a declared parameter table from a map: all required. The
// map may hold other keys (read by the caller before its done()).
template <typename T>
void read_entries(MapReader& m, const ParamInfo<T>* table, size_t count, T* out) {
  for (size_t i = 0; i < count; ++i) {
    const ParamInfo<T>& info = table[i];
    info.set(*out, param_value(m.file(), m.key_path(info.name), m.get(info.name), info));
  }
}

// A map that holds exactly one declared table.
template <typename T>
void read_table(MapReader m, const ParamInfo<T>* table, size_t count, T* out) {
  read_entries(m, table, count, out);
  m.done();
}

template <typename T>
void read_table(MapReader m, const ParamInfo<T>* (*table_of)(size_t*) noexcept, T* out) {
  size_t n = 0;
  const ParamInfo<T>* t = table_of(&n);
  read_table(std::move(m), t, n, out);
}

// The optional `bus:` section (sim_bus/bench_config.h, BusPlan).
void read_bus(MapReader m, int joints, sim::BusPlan* out) {
  const std::string format = m.str("format");
  if (format == "classic") {
    out->format = wire::BusFormat::kClassic;
  } else if (format == "fd") {
    out->format = wire::BusFormat::kFd;
  } else {
    fail(m.file(), m.key_path("format"), "'" + format + "' is not one of classic, fd");
  }
  out->bitrate_bps = m.num("bitrate_bps", 1e4, 1e6, "bit/s");
  out->data_bitrate_bps = m.num("data_bitrate_bps", 1e4, 1.2e7, "bit/s");
  if (out->format == wire::BusFormat::kFd && out->data_bitrate_bps < out->bitrate_bps) {
    fail(m.file(), m.key_path("data_bitrate_bps"),
         "below bitrate_bps (the data phase is the fast one)");
  }
  out->load_limit = m.num("load_limit", 0.01, 1.0, "1");
  out->buses.clear();
  if (m.has("buses")) {
    const YAML::Node list = m.get("buses");
    if (!list.IsSequence() || list.size() == 0) {
      fail(m.file(), m.key_path("buses"), "expected a list of {interface, joints}" + where(list));
    }
    std::vector<int> owner(static_cast<size_t>(joints) + 1, -1);
    for (size_t k = 0; k < list.size(); ++k) {
      const std::string bp = m.key_path("buses") + "[" + std::to_string(k) + "]";
      MapReader b(m.file(), bp, list[k]);
      sim::BusSegment seg;
      seg.interface = b.str("interface");
      if (seg.interface.empty() || seg.interface.size() > 15 ||
          seg.interface.find_first_of("/ \t") != std::string::npos) {
        fail(m.file(), bp + ".interface", "'" + seg.interface + "' is not an interface name");
      }
      for (const sim::BusSegment& other : out->buses) {
        if (other.interface == seg.interface) {
          fail(m.file(), bp + ".interface", seg.interface + " is listed twice");
        }
      }
      const YAML::Node js = b.get("joints");
      if (!js.IsSequence() || js.size() == 0) {
        fail(m.file(), bp + ".joints", "expected a list of joint numbers" + where(js));
      }
      for (size_t i = 0; i < js.size(); ++i) {
        const std::string jp = bp + ".joints[" + std::to_string(i) + "]";
        const double v = number(m.file(), jp, js[i]);
        if (v != std::floor(v) || v < 1 || v > joints) {
          fail(m.file(), jp, "not a joint of this bench (1.." + std::to_string(joints) + ")");
        }
        const int j = static_cast<int>(v);
        if (owner[j] >= 0) {
          fail(m.file(), jp,
               "joint " + std::to_string(j) + " is already on bus " +
                   out->buses[static_cast<size_t>(owner[j])].interface);
        }
        owner[j] = static_cast<int>(out->buses.size());
        seg.joints.push_back(j);
      }
      b.done();
      out->buses.push_back(std::move(seg));
    }
    for (int j = 1; j <= joints; ++j) {
      if (owner[j] < 0)
        fail(m.file(), m.key_path("buses"), "joint " + std::to_string(j) + " is on no bus");
    }
  }
  m.done();
}

std::vector<control::SineTerm> read_trajectory(const std::string& file, const std::string& path,
                                               const YAML::Node& n) {
  if (!n.IsSequence()) fail(file, path, "expected a list of sine terms" + where(n));
  if (n.size() > static_cast<size_t>(control::SineTrajectory::kMaxTerms)) {
    fail(file, path, "at most " + std::to_string(control::SineTrajectory::kMaxTerms) + " terms");
  }
  std::vector<control::SineTerm> out;
  for (size_t i = 0; i < n.size(); ++i) {
    MapReader m(file, path + "[" + std::to_string(i) + "]", n[i]);
    control::SineTerm t;
    t.amplitude_rad = m.num("amplitude_rad", -10, 10, "rad");
    t.omega_rad_s = m.num("omega_rad_s", 0, 1e3, "rad/s");
    t.phase_rad = m.has("phase_rad") ? m.num("phase_rad", -10, 10, "rad") : 0.0;
    m.done();
    out.push_back(t);
  }
  return out;
}

// A situation's list of disturbance entries (may be []): each a map read by
// read_one, every key of it used (MapReader::done).
template <typename T, typename ReadOne>
std::vector<T> read_list(const std::string& file, const std::string& p, MapReader& m,
                         const char* key, ReadOne read_one) {
  const YAML::Node list = m.get(key);
  const std::string path = p + "." + key;
  if (!list.IsSequence()) fail(file, path, "expected a list (may be [])" + where(list));
  std::vector<T> out;
  for (size_t j = 0; j < list.size(); ++j) {
    MapReader h(file, path + "[" + std::to_string(j) + "]", list[j]);
    out.push_back(read_one(h));
    h.done();
  }
  return out;
}

void read_situations(const std::string& file, sim::BenchConfig* b) {
  const YAML::Node root = load_file(file);
  MapReader top(file, "", root);
  const YAML::Node sits = top.get("situations");
  top.done();
  if (!sits.IsMap() || sits.size() == 0) fail(file, "situations", "expected a map of situations");
  for (const auto& kv : sits) {
    sim::Situation s;
    s.name = kv.first.as<std::string>();
    const std::string p = "situations." + s.name;
    MapReader m(file, p, kv.second);
    s.condition = m.str("condition");
    s.duration_s = m.num("duration_s", 1e-3, 1e5, "s");
    s.seed = static_cast<uint64_t>(m.num("seed", 0, 1e15, "1"));
    const double bound = m.num("disturbance_bound_nm", 0, 100, "Nm");
    m.num("trajectory_amplitude_rad", 0, 10, "rad");  // Table 2, informational
    m.num("trajectory_period_s", 0, 1e4, "s");        // Table 2, informational
    const YAML::Node trajs = m.get("trajectories");
    if (!trajs.IsSequence() || trajs.size() == 0)
      fail(file, p + ".trajectories", "expected a list");
    for (size_t j = 0; j < trajs.size(); ++j) {
      s.trajectories.push_back(
          read_trajectory(file, p + ".trajectories[" + std::to_string(j) + "]", trajs[j]));
    }
    s.handshakes = read_list<sim::HandshakeSpec>(file, p, m, "handshakes", [&](MapReader& h) {
      sim::HandshakeSpec x;
      x.start_s = h.num("start_s", 0, 1e5, "s");
      x.end_s = h.num("end_s", x.start_s, 1e5, "s");
      x.amplitude_nm = h.num("amplitude_nm", 0, bound, "Nm (Table 2 bound)");
      x.ramp_s = h.num("ramp_s", 1e-3, 0.5 * (x.end_s - x.start_s) + 1e-3, "s");
      x.freq_min_hz = h.num("freq_min_hz", 0.01, 100, "Hz");
      x.freq_max_hz = h.num("freq_max_hz", x.freq_min_hz, 100, "Hz");
      return x;
    });
    s.pulses = read_list<sim::PulseTrainSpec>(file, p, m, "pulses", [&](MapReader& h) {
      sim::PulseTrainSpec x;
      x.start_s = h.num("start_s", 0, 1e5, "s");
      x.end_s = h.num("end_s", x.start_s, 1e5, "s");
      x.interval_s = h.num("interval_s", 1e-3, 1e5, "s");
      x.width_s = h.num("width_s", 1e-4, x.interval_s, "s");
      x.amplitude_nm = h.num("amplitude_nm", 0, bound, "Nm (Table 2 bound)");
      x.amplitude_min_frac = h.num("amplitude_min_frac", 0, 1, "1");
      return x;
    });
    m.done();
    b->situations[s.name] = s;
  }
}

void read_conditions(const std::string& file, const std::vector<JointControlParams>& per_joint_base,
                     const std::vector<std::map<std::string, std::string>>& base_origin,
                     bool family_margins, sim::BenchConfig* b) {
  const YAML::Node root = load_file(file);
  MapReader top(file, "", root);
  const YAML::Node common = top.get("common");
  const YAML::Node conds = top.get("conditions");
  top.done();
  if (!conds.IsMap() || conds.size() == 0) fail(file, "conditions", "expected a map of conditions");
  size_t count = 0;
  const ParamInfo<JointControlParams>* table = control::joint_control_param_table(&count);
  for (const auto& kv : conds) {
    const std::string name = kv.first.as<std::string>();
    std::vector<JointControlParams> joints;
    for (size_t j = 0; j < per_joint_base.size(); ++j) {
      JointControlParams p = per_joint_base[j];
      std::map<std::string, std::string> origin = base_origin[j];
      read_control_keys(file, "common", common, &p, &origin);
      read_control_keys(file, "conditions." + name, kv.second, &p, &origin);
      for (size_t i = 0; i < count; ++i) {
        if (!origin.count(table[i].name)) {
          fail(file, "conditions." + name,
               std::string("missing controller parameter '") + table[i].name + "' (" +
                   table[i].unit + ", " + table[i].doc + ") for joint " + std::to_string(j + 1));
        }
      }
      const std::string bad = validate_joint_control(p, family_margins);
      if (!bad.empty())
        fail(file, "conditions." + name + " (joint " + std::to_string(j + 1) + ")", bad);
      joints.push_back(p);
    }
    b->control[name] = joints;
  }
}

}  // namespace

namespace {

// The analysis costs ~10 ms per gain set; a bench repeats the same set for
// every joint of a module type, so each distinct set is analysed once. Benches
// may be loaded from several threads (mrm-lab sweep): the cache is locked.
analysis::WorstCase cached_worst_case(const control::JointControlParams& p) {
  static std::mutex mutex;
  static std::vector<std::pair<control::JointControlParams, analysis::WorstCase>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [key, wc] : cache) {
    if (std::memcmp(&key, &p, sizeof p) == 0) return wc;
  }
  cache.emplace_back(
      p, analysis::worst_case(p, analysis::FamilyRange{}, analysis::LawVariant::kFirmware));
  return cache.back().second;
}

}  // namespace

std::string validate_joint_control(const control::JointControlParams& p, bool family_margins) {
  std::ostringstream os;
  // The firmware's own checks (ranges and the law's cross-parameter rules).
  const control::ParamCheck c = control::check_joint_control(p);
  if (!c.ok()) {
    os << c.what << " = " << c.value << " " << c.requirement;
    if (c.rule == control::ParamRule::kRange) os << " [" << c.min << ", " << c.max << "]";
    return os.str();
  }
  // Design for the family (docs/loop-analysis.md): the linearised loop must
  // keep its margins for every arm this module can be built into, carried
  // inertia 0..60 Im gamma^2 and friction estimates off by 30 %.
  if (!family_margins) return "";
  const analysis::WorstCase wc = cached_worst_case(p);
  if (wc.spectral_radius > analysis::kMaxSpectralRadius) {
    os << "gains unstable on an arm this module can be part of: spectral radius "
       << wc.spectral_radius << " > " << analysis::kMaxSpectralRadius << " at a carried inertia of "
       << wc.at_radius.carried_inertia_ratio << " x Im gamma^2, friction slope "
       << wc.at_radius.friction_slope_nms << " Nm s/rad (mrm-loop-analysis shows the range)";
    return os.str();
  }
  if (wc.min_damping < analysis::kMinDamping) {
    os << "gains too lightly damped on an arm this module can be part of: damping ratio "
       << wc.min_damping << " < " << analysis::kMinDamping << " (" << wc.min_damping_hz
       << " Hz) at a carried inertia of " << wc.at_damping.carried_inertia_ratio
       << " x Im gamma^2 (mrm-loop-analysis shows the range)";
    return os.str();
  }
  return "";
}

namespace {
template <typename T>
void table_markdown(std::ostringstream& os, const ParamInfo<T>* t, size_t n) {
  const T defaults;
  os << "| key | unit | range | default | meaning |\n|---|---|---|---|---|\n";
  for (size_t i = 0; i < n; ++i) {
    const control::ParamChoices& c = t[i].choices;
    os << "| `" << t[i].name << "` | " << t[i].unit << " | ";
    if (c.names) {
      for (size_t k = 0; k < c.count; ++k) os << (k ? " \\| " : "") << "`" << c.names[k] << "`";
      os << " | `" << c.names[static_cast<size_t>(t[i].get(defaults))] << "`";
    } else {
      os << "[" << t[i].min << ", " << t[i].max << "] | " << t[i].get(defaults);
    }
    os << " | " << t[i].doc << " |\n";
  }
}
// From a declaration table's accessor: the table is fetched before its size
// is read (as two arguments of one call they would have no order, and the
// size was read before the accessor set it).
template <typename T>
void table_markdown(std::ostringstream& os, const ParamInfo<T>* (*table_of)(size_t*) noexcept) {
  size_t n = 0;
  const ParamInfo<T>* t = table_of(&n);
  table_markdown(os, t, n);
}
}  // namespace

std::string joint_control_params_markdown() {
  std::ostringstream os;
  os << "## Joint controller (conditions.yaml `common` / `conditions.*`, bench "
        "`joints[].controller`)\n\n";
  table_markdown(os, control::joint_control_param_table);
  os << "\n## Joint module supervision (bench `safety`)\n\n";
  table_markdown(os, module::safety_param_table);
  os << "\n## Simulated plant (bench `plant`)\n\n";
  table_markdown(os, sim::plant_param_table);
  os << "\nAlso in `plant`: `sensor_model` (rigid | spring), `disturbance_mode` (A: link side, "
        "sensed | B: motor side, unsensed), `integrator` (optional: rk4 | rosenbrock2, rigid "
        "sensor "
        "only; default rk4), `substeps_per_cycle` (1..10000, integrator steps per control "
        "period).\n";
  os << "\n## Simulated sensors (bench `sensors`)\n\n";
  table_markdown(os, sim::sensor_param_table);
  os << "\n## Each simulated joint (bench `joints[]`)\n\n";
  table_markdown(os, sim::joint_plant_param_table);
  os << "\nAlso in `joints[]`: `axis` (parallel | perpendicular, optional, to the previous "
        "joint's), `trajectory_of_joint`, `trajectory_scale`, `controller` (the table above), "
        "`true_friction` (below).\n";
  os << "\n## True friction of each joint (bench `joints[].true_friction`)\n\n";
  table_markdown(os, sim::true_friction_param_table);
  return os.str();
}

const sim::Situation* load_bench_situation(const std::string& path, const std::string& situation,
                                           sim::BenchConfig* out, std::string* error) {
  if (!load_bench(path, out, error)) return nullptr;
  const auto it = out->situations.find(situation);
  if (it == out->situations.end()) {
    *error = "--situation " + situation + ": not a situation of " + path;
    return nullptr;
  }
  return &it->second;
}

const sim::Situation* load_bench_situation_or_report(const char* program, const std::string& path,
                                                     const std::string& situation,
                                                     sim::BenchConfig* out) {
  std::string error;
  const sim::Situation* sit = load_bench_situation(path, situation, out, &error);
  if (!sit) std::fprintf(stderr, "%s: %s\n", program, error.c_str());
  return sit;
}

bool load_bench(const std::string& path, sim::BenchConfig* out, std::string* error,
                const LoadOptions& options) {
  if (path.empty()) {  // default_bench_config() found nothing
    *error = bench_config_search_text();
    return false;
  }
  try {
    sim::BenchConfig b;
    b.source = path;
    const YAML::Node root = load_file(path);
    MapReader top(path, "", root);
    MapReader bench(path, "bench", top.get("bench"));
    b.name = bench.str("name");
    const fs::path dir = fs::path(path).parent_path();
    const std::string conditions_file = (dir / bench.str("conditions_file")).string();
    const std::string situations_file = (dir / bench.str("situations_file")).string();
    b.period_s = bench.num("period_s", 1e-5, 0.1, "s");
    b.amplifier_watchdog_cycles =
        static_cast<uint32_t>(bench.num("amplifier_watchdog_cycles", 1, 1e6, "cycles"));
    b.lockstep_timeout_s = bench.num("lockstep_timeout_s", 1e-3, 600, "s");
    bench.done();
    const bool has_bus = top.has("bus");
    const YAML::Node bus = has_bus ? top.get("bus") : YAML::Node();

    size_t safety_count = 0;
    const auto* safety_table = module::safety_param_table(&safety_count);
    read_table(MapReader(path, "safety", top.get("safety")), safety_table, safety_count, &b.safety);
    const module::SafetyParams& sp = b.safety;
    if (std::floor(sp.sensor_fault_cycles) != sp.sensor_fault_cycles ||
        std::floor(sp.status_every_cycles) != sp.status_every_cycles) {
      fail(path, "safety", "sensor_fault_cycles and status_every_cycles are whole numbers");
    }
    if (sp.position_warn_rad > sp.position_limit_rad) {
      fail(path, "safety.position_warn_rad", "must not exceed position_limit_rad");
    }
    if (sp.velocity_warn_rad_s > sp.velocity_limit_rad_s) {
      fail(path, "safety.velocity_warn_rad_s", "must not exceed velocity_limit_rad_s");
    }

    MapReader plant(path, "plant", top.get("plant"));
    size_t plant_count = 0;
    const auto* plant_table = sim::plant_param_table(&plant_count);
    read_entries(plant, plant_table, plant_count, &b.plant);
    const std::string model = plant.str("sensor_model");
    if (model == "rigid")
      b.plant.sensor_model = sim::SensorModel::kRigid;
    else if (model == "spring")
      b.plant.sensor_model = sim::SensorModel::kSpring;
    else
      fail(path, "plant.sensor_model", "'" + model + "' is not one of rigid, spring");
    b.plant.substeps_per_cycle = static_cast<int>(plant.num("substeps_per_cycle", 1, 10000, "1"));
    // Optional (default rk4): the integrator of sim_bus/plant.h.
    const std::string integrator = plant.has("integrator") ? plant.str("integrator") : "rk4";
    if (integrator == "rk4") {
      b.plant.integrator = sim::PlantParams::Integrator::kRk4;
    } else if (integrator == "rosenbrock2") {
      b.plant.integrator = sim::PlantParams::Integrator::kRosenbrock2;
      if (b.plant.sensor_model == sim::SensorModel::kSpring)
        fail(path, "plant.integrator",
             "rosenbrock2 is for the rigid sensor only (the spring's stiffness is not in its "
             "matrix); use rk4");
    } else {
      fail(path, "plant.integrator", "'" + integrator + "' is not one of rk4, rosenbrock2");
    }
    const std::string mode = plant.str("disturbance_mode");
    if (mode == "A")
      b.plant.disturbance_mode = sim::DisturbanceMode::kA;
    else if (mode == "B")
      b.plant.disturbance_mode = sim::DisturbanceMode::kB;
    else
      fail(path, "plant.disturbance_mode", "'" + mode + "' is not one of A, B");
    plant.done();

    read_table(MapReader(path, "sensors", top.get("sensors")), sim::sensor_param_table,
               &b.plant.sensors);

    const YAML::Node joints = top.get("joints");
    top.done();
    if (!joints.IsSequence() || joints.size() == 0 || joints.size() > sim::kMaxJoints) {
      fail(path, "joints",
           "expected a list of 1 to " + std::to_string(sim::kMaxJoints) + " joints");
    }
    b.plant.n = static_cast<int>(joints.size());
    std::vector<JointControlParams> base;
    std::vector<std::map<std::string, std::string>> origin;
    for (size_t i = 0; i < joints.size(); ++i) {
      const std::string jp = "joints[" + std::to_string(i) + "]";
      MapReader j(path, jp, joints[i]);
      sim::JointPlantParams& pj = b.plant.joints[i];
      // Optional (default parallel): relative to the previous joint's axis.
      if (j.has("axis")) {
        const std::string axis = j.str("axis");
        if (axis == "parallel") {
          pj.axis = sim::JointAxis::kParallel;
        } else if (axis == "perpendicular") {
          pj.axis = sim::JointAxis::kPerpendicular;
        } else {
          fail(path, jp + ".axis", "'" + axis + "' is not one of parallel, perpendicular");
        }
        if (i == 0 && pj.axis != sim::JointAxis::kParallel) {
          fail(path, jp + ".axis",
               "joint 1 turns about the base's horizontal axis: only 'parallel' (there is no "
               "previous joint to be perpendicular to)");
        }
      }
      size_t joint_count = 0;
      const auto* joint_table = sim::joint_plant_param_table(&joint_count);
      read_entries(j, joint_table, joint_count, &pj);
      if (pj.link_com_m > pj.link_length_m) {
        std::ostringstream os;
        os << pj.link_com_m << " m is beyond the link's end (link_length_m " << pj.link_length_m
           << ")" << where(joints[i]["link_com_m"]);
        fail(path, jp + ".link_com_m", os.str());
      }
      sim::JointBench jb;
      jb.trajectory_of_joint = static_cast<int>(j.num("trajectory_of_joint", 1, 8, "1"));
      jb.trajectory_scale = j.num("trajectory_scale", -10, 10, "1");
      b.joints.push_back(jb);
      read_table(MapReader(path, jp + ".true_friction", j.get("true_friction")),
                 sim::true_friction_param_table, &pj.friction);
      // The controller knows its own module's rotor, gear and period exactly.
      JointControlParams cp;
      std::map<std::string, std::string> o;
      cp.rotor_inertia_kgm2 = pj.rotor_inertia_kgm2;
      cp.gear_ratio = pj.gear_ratio;
      cp.period_s = b.period_s;
      o["rotor_inertia_kgm2"] = path + " " + jp + ".rotor_inertia_kgm2";
      o["gear_ratio"] = path + " " + jp + ".gear_ratio";
      o["period_s"] = path + " bench.period_s";
      read_control_keys(path, jp + ".controller", j.get("controller"), &cp, &o);
      j.done();
      base.push_back(cp);
      origin.push_back(o);
    }
    if (has_bus) read_bus(MapReader(path, "bus", bus), b.plant.n, &b.bus);
    read_conditions(conditions_file, base, origin, options.family_margins, &b);
    read_situations(situations_file, &b);
    for (const auto& [name, s] : b.situations) {
      if (!b.control.count(s.condition)) {
        fail(situations_file, "situations." + name + ".condition",
             "'" + s.condition + "' is not a condition of " + conditions_file);
      }
      for (size_t i = 0; i < b.joints.size(); ++i) {
        if (b.joints[i].trajectory_of_joint > static_cast<int>(s.trajectories.size())) {
          fail(path, "joints[" + std::to_string(i) + "].trajectory_of_joint",
               "situation '" + name + "' has only " + std::to_string(s.trajectories.size()) +
                   " trajectories");
        }
      }
    }
    *out = std::move(b);
    return true;
  } catch (const LoadError& e) {
    *error = e.message;
  } catch (const YAML::Exception& e) {
    *error = path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
  }
  return false;
}

}  // namespace mrm::config
