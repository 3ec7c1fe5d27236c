#include "tools/common/config_loader.h"

#include <cstring>
#include <mutex>
#include <utility>
#include <vector>

#include "tools/loop_analysis/closed_loop_model.h"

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

// A number, or "pi", "pi/20", "2*pi", "2*pi/3" for readability of Table 2.
double number(const std::string& file, const std::string& key, const YAML::Node& n) {
  if (!n.IsScalar()) fail(file, key, "expected a number" + where(n));
  const std::string s = n.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() && *end == '\0' && std::isfinite(v)) return v;
  // [a*]pi[/b]
  double a = 1.0, b = 1.0;
  std::string rest = s;
  if (!rest.empty() && rest[0] == '-') {
    a = -1.0;
    rest = rest.substr(1);
  }
  const size_t star = rest.find('*');
  if (star != std::string::npos) {
    a *= std::strtod(rest.substr(0, star).c_str(), &end);
    if (*end != '\0') fail(file, key, "cannot read '" + s + "' as a number" + where(n));
    rest = rest.substr(star + 1);
  }
  const size_t slash = rest.find('/');
  std::string head = rest.substr(0, slash);
  if (slash != std::string::npos) {
    b = std::strtod(rest.substr(slash + 1).c_str(), &end);
    if (*end != '\0' || b == 0.0) fail(file, key, "cannot read '" + s + "' as a number" + where(n));
  }
  if (head != "pi") fail(file, key, "cannot read '" + s + "' as a number" + where(n));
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
    const double v = number(file, kp, kv.second);
    if (v < info->min || v > info->max) {
      std::ostringstream os;
      os << v << " is out of range [" << info->min << ", " << info->max << "] " << info->unit
         << where(kv.second);
      fail(file, kp, os.str());
    }
    p->*(info->member) = v;
    (*origin)[key] = file + " " + kp;
  }
}

// Every entry of a declared parameter table from one map: all required.
template <typename T>
void read_table(MapReader m, const ParamInfo<T>* table, size_t count, T* out) {
  for (size_t i = 0; i < count; ++i) {
    out->*(table[i].member) = m.num(table[i].name, table[i].min, table[i].max, table[i].unit);
  }
  m.done();
}

void read_friction(MapReader m, sim::TrueFriction* f) {
  f->bf_nms_per_rad = m.num("bf_nms_per_rad", 0, 10, "Nm*s/rad");
  f->fc_nm = m.num("fc_nm", 0, 10, "Nm");
  f->fs_nm = m.num("fs_nm", 0, 10, "Nm");
  f->ftau_s2_per_rad2 = m.num("ftau_s2_per_rad2", 0, 1e4, "s^2/rad^2");
  f->fq_amplitude_nm = m.num("fq_amplitude_nm", 0, 10, "Nm");
  f->fq_wavenumber = m.num("fq_wavenumber", 0, 1e3, "1/rad");
  f->stiction_v_rad_s = m.num("stiction_v_rad_s", 1e-7, 1, "rad/s");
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
    const YAML::Node hs = m.get("handshakes");
    if (!hs.IsSequence()) fail(file, p + ".handshakes", "expected a list (may be [])" + where(hs));
    for (size_t j = 0; j < hs.size(); ++j) {
      MapReader h(file, p + ".handshakes[" + std::to_string(j) + "]", hs[j]);
      sim::HandshakeSpec x;
      x.start_s = h.num("start_s", 0, 1e5, "s");
      x.end_s = h.num("end_s", x.start_s, 1e5, "s");
      x.amplitude_nm = h.num("amplitude_nm", 0, bound, "Nm (Table 2 bound)");
      x.ramp_s = h.num("ramp_s", 1e-3, 0.5 * (x.end_s - x.start_s) + 1e-3, "s");
      x.freq_min_hz = h.num("freq_min_hz", 0.01, 100, "Hz");
      x.freq_max_hz = h.num("freq_max_hz", x.freq_min_hz, 100, "Hz");
      h.done();
      s.handshakes.push_back(x);
    }
    const YAML::Node ps = m.get("pulses");
    if (!ps.IsSequence()) fail(file, p + ".pulses", "expected a list (may be [])" + where(ps));
    for (size_t j = 0; j < ps.size(); ++j) {
      MapReader h(file, p + ".pulses[" + std::to_string(j) + "]", ps[j]);
      sim::PulseTrainSpec x;
      x.start_s = h.num("start_s", 0, 1e5, "s");
      x.end_s = h.num("end_s", x.start_s, 1e5, "s");
      x.interval_s = h.num("interval_s", 1e-3, 1e5, "s");
      x.width_s = h.num("width_s", 1e-4, x.interval_s, "s");
      x.amplitude_nm = h.num("amplitude_nm", 0, bound, "Nm (Table 2 bound)");
      x.amplitude_min_frac = h.num("amplitude_min_frac", 0, 1, "1");
      h.done();
      s.pulses.push_back(x);
    }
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
  const double r = p.tsm_q / p.tsm_p;
  if (!(r > 0.5 && r < 1.0)) {
    os << "tsm_q / tsm_p = " << r
       << " must lie in (0.5, 1) for a nonsingular terminal sliding mode";
    return os.str();
  }
  const double w0h = p.eso_omega0_rad_s * p.period_s;
  if (w0h >= 1.0) {  // forward Euler: the observer's own poles sit at 1 - w0 h
    os << "eso_omega0_rad_s * period_s = " << w0h
       << " must be below 1 (the forward-Euler observer's poles are at 1 - omega0 h)";
    return os.str();
  }
  // Discrete boundary layers (docs/control-law.md step 5): b0 h (rho_f/eps_f +
  // sum rho_n Y_n^2 / eps_n) <= 0.5, with |Y_n| <= 1 for the sat entries and
  // the velocity entry bounded by 1 rad/s.
  const double b0h = p.period_s / (p.rotor_inertia_kgm2 * p.gear_ratio);
  const double layer = b0h * (p.rho_f_nm / p.eps_f_rad_s + 3.0 * p.rho_n_nm / p.eps_n);
  if (layer > 0.5) {
    os << "boundary layers too thin for the sample rate: b0 h (rho_f/eps_f + 3 rho_n/eps_n) = "
       << layer << " > 0.5";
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
    os << "| `" << t[i].name << "` | " << t[i].unit << " | [" << t[i].min << ", " << t[i].max
       << "] | " << defaults.*(t[i].member) << " | " << t[i].doc << " |\n";
  }
}
}  // namespace

std::string joint_control_params_markdown() {
  std::ostringstream os;
  size_t n = 0;
  os << "## Joint controller (conditions.yaml `common` / `conditions.*`, bench "
        "`joints[].controller`)\n\n";
  table_markdown(os, control::joint_control_param_table(&n), n);
  os << "\n## Joint module supervision (bench `safety`)\n\n";
  table_markdown(os, module::safety_param_table(&n), n);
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

bool load_bench(const std::string& path, sim::BenchConfig* out, std::string* error,
                const LoadOptions& options) {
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

    size_t safety_count = 0;
    const auto* safety_table = module::safety_param_table(&safety_count);
    read_table(MapReader(path, "safety", top.get("safety")), safety_table, safety_count, &b.safety);
    const module::SafetyParams& sp = b.safety;
    if (std::floor(sp.sensor_fault_cycles) != sp.sensor_fault_cycles ||
        std::floor(sp.status_every_cycles) != sp.status_every_cycles ||
        std::floor(sp.fallback_mode) != sp.fallback_mode) {
      fail(path, "safety",
           "sensor_fault_cycles, status_every_cycles and fallback_mode are whole numbers");
    }
    if (sp.position_warn_rad > sp.position_limit_rad) {
      fail(path, "safety.position_warn_rad", "must not exceed position_limit_rad");
    }
    if (sp.velocity_warn_rad_s > sp.velocity_limit_rad_s) {
      fail(path, "safety.velocity_warn_rad_s", "must not exceed velocity_limit_rad_s");
    }

    MapReader plant(path, "plant", top.get("plant"));
    b.plant.gravity_m_s2 = plant.num("gravity_m_s2", 0, 100, "m/s^2");
    const std::string model = plant.str("sensor_model");
    if (model == "rigid")
      b.plant.sensor_model = sim::SensorModel::kRigid;
    else if (model == "spring")
      b.plant.sensor_model = sim::SensorModel::kSpring;
    else
      fail(path, "plant.sensor_model", "'" + model + "' is not one of rigid, spring");
    b.plant.spring_stiffness_nm_per_rad =
        plant.num("spring_stiffness_nm_per_rad", 1, 1e8, "Nm/rad");
    b.plant.spring_damping_ratio = plant.num("spring_damping_ratio", 0, 10, "1");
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

    MapReader sensors(path, "sensors", top.get("sensors"));
    b.plant.sensors.encoder_resolution_rad =
        sensors.num("encoder_resolution_rad", 1e-9, 0.1, "rad");
    b.plant.sensors.torque_bias_nm = sensors.num("torque_bias_nm", -10, 10, "Nm");
    b.plant.sensors.torque_noise_sigma_nm = sensors.num("torque_noise_sigma_nm", 0, 10, "Nm");
    sensors.done();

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
      pj.link_mass_kg = j.num("link_mass_kg", 1e-6, 1e3, "kg");
      pj.link_length_m = j.num("link_length_m", 1e-4, 10, "m");
      pj.link_com_m = j.num("link_com_m", 0, pj.link_length_m, "m (within the link)");
      pj.link_inertia_kgm2 = j.num("link_inertia_kgm2", 1e-9, 1e3, "kg*m^2");
      pj.rotor_inertia_kgm2 = j.num("rotor_inertia_kgm2", 1e-9, 1, "kg*m^2");
      pj.gear_ratio = j.num("gear_ratio", 1, 1e4, "1");
      pj.disturbance_gain = j.num("disturbance_gain", 0, 10, "1");
      sim::JointBench jb;
      jb.trajectory_of_joint = static_cast<int>(j.num("trajectory_of_joint", 1, 8, "1"));
      jb.trajectory_scale = j.num("trajectory_scale", -10, 10, "1");
      b.joints.push_back(jb);
      read_friction(MapReader(path, jp + ".true_friction", j.get("true_friction")), &pj.friction);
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
