// SPDX-License-Identifier: Apache-2.0
#include "arm_config/arm_loader.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <utility>

#include "arm_config/config_search.h"
#include "firmware/control/joint_params_check.h"

namespace mrm::config {

namespace {

namespace fs = std::filesystem;
using control::JointControlParams;
using control::ParamInfo;

using Origins = std::map<std::string, std::string>;  // controller key -> where it was set

const ParamInfo<JointControlParams>& control_param(const std::string& name) {
  size_t n = 0;
  const ParamInfo<JointControlParams>* t = control::joint_control_param_table(&n);
  for (size_t i = 0; i < n; ++i) {
    if (name == t[i].name) return t[i];
  }
  static const ParamInfo<JointControlParams> kNone{};
  return kNone;
}

// Assigns controller parameters from a map; each key at most once across all
// sources (`origin` remembers where each came from).
void read_control_keys(const std::string& file, const std::string& path, const YAML::Node& node,
                       JointControlParams* p, Origins* origin) {
  if (!node.IsMap()) fail(file, path, "expected a map of controller parameters" + where(node));
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string kp = path + "." + key;
    const ParamInfo<JointControlParams>& info = control_param(key);
    if (!info.name) fail(file, kp, "unknown controller parameter" + where(kv.first));
    if (origin->count(key)) fail(file, kp, "already set in " + (*origin)[key]);
    info.set(*p, param_value(file, kp, kv.second, info));
    (*origin)[key] = file + " " + kp;
  }
}

void read_bus_segments(MapReader& m, int joints, arm::BusPlan* out) {
  const YAML::Node list = m.get("buses");
  if (!list.IsSequence() || list.size() == 0) {
    fail(m.file(), m.key_path("buses"), "expected a list of {interface, joints}" + where(list));
  }
  std::vector<int> owner(static_cast<size_t>(joints) + 1, -1);
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string bp = m.key_path("buses") + "[" + std::to_string(k) + "]";
    MapReader b(m.file(), bp, list[k]);
    arm::BusSegment seg;
    seg.interface = b.str("interface");
    if (seg.interface.empty() || seg.interface.size() > 15 ||
        seg.interface.find_first_of("/ \t") != std::string::npos) {
      fail(m.file(), bp + ".interface", "'" + seg.interface + "' is not an interface name");
    }
    for (const arm::BusSegment& other : out->buses) {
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

// The optional `bus:` section (arm_config.h, BusPlan).
void read_bus(MapReader m, int joints, arm::BusPlan* out) {
  const std::string format = m.str("format");
  if (format == "classic") {
    out->format = wire::BusFormat::kClassic;
  } else if (format == "fd") {
    out->format = wire::BusFormat::kFd;
  } else {
    fail(m.file(), m.key_path("format"), "'" + format + "' is not one of classic, fd");
  }
  if (m.has("authenticate")) {
    const std::string a = m.str("authenticate");
    if (a != "true" && a != "false")
      fail(m.file(), m.key_path("authenticate"), "'" + a + "' is not true or false");
    out->authenticate = a == "true";
  }
  if (m.has("key_file")) out->key_file = m.str("key_file");
  if (out->authenticate && out->format != wire::BusFormat::kFd) {
    fail(m.file(), m.key_path("authenticate"),
         "needs format fd: a classic frame has no room for the 4-byte tag (PROTOCOL.md, "
         "Authentication)");
  }
  if (out->authenticate && out->key_file.empty())
    fail(m.file(), m.key_path("key_file"), "missing: authenticate needs the master's key file");
  read_entries(m, arm::bus_param_table, out);
  if (out->format == wire::BusFormat::kFd && out->data_bitrate_bps < out->bitrate_bps) {
    fail(m.file(), m.key_path("data_bitrate_bps"),
         "below bitrate_bps (the data phase is the fast one)");
  }
  out->buses.clear();
  if (m.has("buses")) read_bus_segments(m, joints, out);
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
    read_entries(m, arm::sine_term_param_table, &t);
    // Optional (default 0): the phase.
    t.phase_rad = m.has("phase_rad") ? m.num("phase_rad", -10, 10, "rad") : 0.0;
    m.done();
    out.push_back(t);
  }
  return out;
}

void read_situations(const std::string& file, arm::ArmConfig* arm, ArmFileExtension* ext) {
  const YAML::Node root = load_file(file);
  MapReader top(file, "", root);
  const YAML::Node sits = top.get("situations");
  top.done();
  if (!sits.IsMap() || sits.size() == 0) fail(file, "situations", "expected a map of situations");
  for (const auto& kv : sits) {
    arm::Situation s;
    s.name = kv.first.as<std::string>();
    const std::string p = "situations." + s.name;
    MapReader m(file, p, kv.second);
    s.condition = m.str("condition");
    read_entries(m, arm::situation_param_table, &s);
    const YAML::Node trajs = m.get("trajectories");
    if (!trajs.IsSequence() || trajs.size() == 0)
      fail(file, p + ".trajectories", "expected a list");
    for (size_t j = 0; j < trajs.size(); ++j) {
      s.trajectories.push_back(
          read_trajectory(file, p + ".trajectories[" + std::to_string(j) + "]", trajs[j]));
    }
    if (ext) {
      ext->read_situation(s.name, m);
    } else {
      for (const std::string& k : bench_only_keys().situation) m.skip(k);
    }
    m.done();
    arm->situations[s.name] = s;
  }
}

void read_conditions(const std::string& file, const std::vector<JointControlParams>& per_joint_base,
                     const std::vector<Origins>& base_origin, ArmFileExtension* ext,
                     arm::ArmConfig* arm) {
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
      Origins origin = base_origin[j];
      read_control_keys(file, "common", common, &p, &origin);
      read_control_keys(file, "conditions." + name, kv.second, &p, &origin);
      for (size_t i = 0; i < count; ++i) {
        if (!origin.count(table[i].name) && !control::joint_control_param_optional(table[i].name)) {
          fail(file, "conditions." + name,
               std::string("missing controller parameter '") + table[i].name + "' (" +
                   table[i].unit + ", " + table[i].doc + ") for joint " + std::to_string(j + 1));
        }
      }
      std::string bad = check_controller_params(p);
      if (bad.empty() && ext) bad = ext->check_controller(p);
      if (!bad.empty())
        fail(file, "conditions." + name + " (joint " + std::to_string(j + 1) + ")", bad);
      joints.push_back(p);
    }
    arm->control[name] = joints;
  }
}

// An `interaction` map (firmware/interaction/interaction_params.h): every
// key optional, over what *p holds; the combination checked.
void read_interaction(const std::string& path, MapReader m, interaction::InteractionParams* p) {
  size_t n = 0;
  const control::ParamInfo<interaction::InteractionParams>* t =
      interaction::interaction_param_table(&n);
  for (size_t i = 0; i < n; ++i) {
    if (m.has(t[i].name)) read_entry(m, t[i], p);
  }
  const std::string at = m.key_path("");
  m.done();
  require_whole(path, at + "yield_enable", p->yield_enable);
  require_whole(path, at + "beat_min_pulses", p->beat_min_pulses);
  if (p->min_lobe_s >= p->tap_max_s) fail(path, at + "min_lobe_s", "must be below tap_max_s");
  if (p->tap_max_s >= p->gap_s) fail(path, at + "tap_max_s", "must be below gap_s");
}

// joints[i]: the module's rotor and gear (the controller knows them exactly),
// its trajectory, its controller's model estimates.
void read_joint(const std::string& path, size_t i, MapReader& j, const arm::ArmConfig& a,
                ArmFileExtension* ext, JointControlParams* cp, Origins* o, arm::ArmJoint* out) {
  const std::string jp = "joints[" + std::to_string(i) + "]";
  for (const char* key : {"rotor_inertia_kgm2", "gear_ratio"}) {
    read_entry(j, control_param(key), cp);
    (*o)[key] = path + " " + jp + "." + key;
  }
  cp->period_s = a.period_s;
  (*o)["period_s"] = path + " bench.period_s";
  if (ext) {
    ext->read_joint(i, j, *cp);
  } else {
    for (const std::string& k : bench_only_keys().joint) j.skip(k);
  }
  read_entries(j, arm::arm_joint_param_table, out);
  out->interaction = a.interaction;
  if (j.has("interaction")) {
    read_interaction(path, MapReader(path, jp + ".interaction", j.get("interaction")),
                     &out->interaction);
  }
  const bool optional = ext && ext->controller_estimates_optional();
  if (!optional || j.has("controller"))
    read_control_keys(path, jp + ".controller", j.get("controller"), cp, o);
  // The estimates may be absent (an unidentified module keeps only what it
  // declares of itself there, or no section at all): their defaults.
  for (const char* key : {"bf_hat_nms_per_rad", "fc_hat_nm", "fs_hat_nm", "ftau_hat_s2_per_rad2"}) {
    if (optional && !o->count(key)) (*o)[key] = path + " " + jp + ": not given (default)";
  }
  j.done();
}

void check_situations(const std::string& path, const std::string& conditions_file,
                      const std::string& situations_file, const arm::ArmConfig& a) {
  for (const auto& [name, s] : a.situations) {
    if (!a.control.count(s.condition)) {
      fail(situations_file, "situations." + name + ".condition",
           "'" + s.condition + "' is not a condition of " + conditions_file);
    }
    for (size_t i = 0; i < a.joints.size(); ++i) {
      if (a.joints[i].trajectory_of_joint > static_cast<int>(s.trajectories.size())) {
        fail(path, "joints[" + std::to_string(i) + "].trajectory_of_joint",
             "situation '" + name + "' has only " + std::to_string(s.trajectories.size()) +
                 " trajectories");
      }
    }
  }
}

void read_safety(const std::string& path, MapReader m, module::SafetyParams* sp) {
  read_table(std::move(m), module::safety_param_table, sp);
  require_whole(path, "safety.sensor_fault_cycles", sp->sensor_fault_cycles);
  require_whole(path, "safety.status_every_cycles", sp->status_every_cycles);
  if (sp->position_warn_rad > sp->position_limit_rad) {
    fail(path, "safety.position_warn_rad", "must not exceed position_limit_rad");
  }
  if (sp->velocity_warn_rad_s > sp->velocity_limit_rad_s) {
    fail(path, "safety.velocity_warn_rad_s", "must not exceed velocity_limit_rad_s");
  }
}

void load(const std::string& path, ArmFileExtension* ext, bool key_record, arm::ArmConfig* a) {
  a->source = path;
  const YAML::Node root = load_file(path);
  MapReader top(path, "", root);
  MapReader bench(path, "bench", top.get("bench"));
  a->name = bench.str("name");
  const fs::path dir = fs::path(path).parent_path();
  const std::string conditions_file = (dir / bench.str("conditions_file")).string();
  const std::string situations_file = (dir / bench.str("situations_file")).string();
  read_entries(bench, arm::arm_param_table, a);
  if (ext) {
    ext->read_bench(bench);
  } else {
    for (const std::string& k : bench_only_keys().bench) bench.skip(k);
  }
  bench.done();
  const bool has_bus = top.has("bus");
  const YAML::Node bus = has_bus ? top.get("bus") : YAML::Node();
  read_safety(path, MapReader(path, "safety", top.get("safety")), &a->safety);
  if (top.has("interaction")) {
    read_interaction(path, MapReader(path, "interaction", top.get("interaction")), &a->interaction);
  }
  if (ext) {
    ext->read_top(top);
  } else {
    for (const std::string& k : bench_only_keys().top) top.skip(k);
  }
  const YAML::Node joints = top.get("joints");
  top.done();
  if (!joints.IsSequence() || joints.size() == 0 || joints.size() > arm::kMaxJoints) {
    fail(path, "joints", "expected a list of 1 to " + std::to_string(arm::kMaxJoints) + " joints");
  }
  std::vector<JointControlParams> base;
  std::vector<Origins> origin;
  for (size_t i = 0; i < joints.size(); ++i) {
    MapReader j(path, "joints[" + std::to_string(i) + "]", joints[i]);
    JointControlParams cp;
    Origins o;
    arm::ArmJoint aj;
    read_joint(path, i, j, *a, ext, &cp, &o, &aj);
    a->joints.push_back(aj);
    base.push_back(cp);
    origin.push_back(o);
  }
  if (has_bus) read_bus(MapReader(path, "bus", bus), a->n(), &a->bus);
  if (a->bus.authenticate) a->bus.key_file = (dir / a->bus.key_file).string();
  if (a->bus.authenticate && key_record) {
    // The master's record of every node's key (arm_config/key_file.h).
    std::string error;
    if (!arm::load_key_file(a->bus.key_file, &a->bus.keys, &error))
      fail(path, "bus.key_file", error);
    for (int j = 0; j <= a->n(); ++j) {
      if (!a->bus.keys.count(j)) {
        fail(path, "bus.key_file",
             "key file " + a->bus.key_file + ": the master's record has no key for node " +
                 std::to_string(j));
      }
    }
  }
  read_conditions(conditions_file, base, origin, ext, a);
  read_situations(situations_file, a, ext);
  check_situations(path, conditions_file, situations_file, *a);
}

}  // namespace

const BenchOnlyKeys& bench_only_keys() {
  static const BenchOnlyKeys kKeys{
      {"plant", "sensors"},
      {"amplifier_watchdog_cycles"},
      {"axis", "link_mass_kg", "link_length_m", "link_com_m", "link_inertia_kgm2",
       "disturbance_gain", "true_friction"},
      {"disturbance_bound_nm", "handshakes", "pulses"},
  };
  return kKeys;
}

std::string check_controller_params(const control::JointControlParams& p) {
  const control::ParamCheck c = control::check_joint_control(p);
  if (c.ok()) return "";
  std::ostringstream os;
  os << c.what << " = " << c.value << " " << c.requirement;
  if (c.rule == control::ParamRule::kRange) os << " [" << c.min << ", " << c.max << "]";
  return os.str();
}

bool load_arm(const std::string& path, arm::ArmConfig* out, std::string* error,
              ArmFileExtension* extension, bool key_record) {
  if (path.empty()) {  // default_bench_config() found nothing
    *error = bench_config_search_text();
    return false;
  }
  try {
    arm::ArmConfig a;
    load(path, extension, key_record, &a);
    *out = std::move(a);
    return true;
  } catch (const LoadError& e) {
    *error = e.message;
  } catch (const YAML::Exception& e) {
    *error = path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
  }
  return false;
}

const arm::Situation* find_situation(const arm::ArmConfig& config, const std::string& situation,
                                     std::string* error) {
  const auto it = config.situations.find(situation);
  if (it != config.situations.end()) return &it->second;
  *error = "--situation " + situation + ": not a situation of " + config.source;
  return nullptr;
}

const arm::Situation* report_missing(const char* program, const arm::Situation* sit,
                                     const std::string& error) {
  if (!sit) std::fprintf(stderr, "%s: %s\n", program, error.c_str());
  return sit;
}

const arm::Situation* load_arm_situation(const std::string& path, const std::string& situation,
                                         arm::ArmConfig* out, std::string* error, bool key_record) {
  return load_arm(path, out, error, nullptr, key_record) ? find_situation(*out, situation, error)
                                                         : nullptr;
}

}  // namespace mrm::config
