// SPDX-License-Identifier: Apache-2.0
#include "bench_config/bench_loader.h"

#include <sstream>
#include <utility>

#include "arm_config/arm_loader.h"
#include "bench_config/family_check.h"

namespace mrm::config {

namespace {

// A situation's list of contact entries (may be []): each a map read by
// read_one, every key of it used (MapReader::done).
template <typename T, typename ReadOne>
std::vector<T> read_list(MapReader& m, const char* key, ReadOne read_one) {
  const YAML::Node list = m.get(key);
  const std::string path = m.key_path(key);
  if (!list.IsSequence()) fail(m.file(), path, "expected a list (may be [])" + where(list));
  std::vector<T> out;
  for (size_t j = 0; j < list.size(); ++j) {
    MapReader h(m.file(), path + "[" + std::to_string(j) + "]", list[j]);
    out.push_back(read_one(h));
    h.done();
  }
  return out;
}

sim::Contacts read_contacts(MapReader& m) {
  sim::Contacts c;
  const double bound = m.num("disturbance_bound_nm", 0, 100, "Nm");
  c.handshakes = read_list<sim::HandshakeSpec>(m, "handshakes", [&](MapReader& h) {
    sim::HandshakeSpec x;
    read_entries(h, sim::handshake_param_table, &x);
    h.require_range("end_s", x.end_s, x.start_s, 1e5, "s");
    h.require_range("amplitude_nm", x.amplitude_nm, 0, bound, "Nm (Table 2 bound)");
    h.require_range("ramp_s", x.ramp_s, 1e-3, 0.5 * (x.end_s - x.start_s) + 1e-3, "s");
    h.require_range("freq_max_hz", x.freq_max_hz, x.freq_min_hz, 100, "Hz");
    return x;
  });
  c.pulses = read_list<sim::PulseTrainSpec>(m, "pulses", [&](MapReader& h) {
    sim::PulseTrainSpec x;
    read_entries(h, sim::pulse_train_param_table, &x);
    h.require_range("end_s", x.end_s, x.start_s, 1e5, "s");
    h.require_range("width_s", x.width_s, 1e-4, x.interval_s, "s");
    h.require_range("amplitude_nm", x.amplitude_nm, 0, bound, "Nm (Table 2 bound)");
    return x;
  });
  return c;
}

// The friction drift's keys, each optional (its default: no drift).
void read_friction_drift(MapReader& plant, sim::FrictionDrift* d) {
  size_t n = 0;
  const control::ParamInfo<sim::FrictionDrift>* t = sim::friction_drift_param_table(&n);
  for (size_t i = 0; i < n; ++i) {
    if (plant.has(t[i].name)) read_entry(plant, t[i], d);
  }
}

void read_plant(MapReader plant, sim::PlantParams* p) {
  read_entries(plant, sim::plant_param_table, p);
  read_friction_drift(plant, &p->friction_drift);
  p->substeps_per_cycle = static_cast<int>(plant.num("substeps_per_cycle", 1, 10000, "1"));
  // Optional (default rk4): the integrator of sim_bus/plant.h.
  p->integrator = plant.has("integrator") ? read_enum<sim::Integrator>(plant, "integrator")
                                          : sim::Integrator::kRk4;
  plant.done();
}

// What a bench file holds beyond the arm.
class BenchExtension : public ArmFileExtension {
 public:
  BenchExtension(sim::BenchConfig* bench, bool family_margins, bool estimates_optional)
      : b_(bench), family_margins_(family_margins), estimates_optional_(estimates_optional) {}
  bool controller_estimates_optional() const override { return estimates_optional_; }

  void read_bench(MapReader& bench) override {
    b_->amplifier_watchdog_cycles =
        static_cast<uint32_t>(bench.num("amplifier_watchdog_cycles", 1, 1e6, "cycles"));
  }
  void read_top(MapReader& top) override {
    read_plant(MapReader(top.file(), "plant", top.get("plant")), &b_->plant);
    read_table(MapReader(top.file(), "sensors", top.get("sensors")), sim::sensor_param_table,
               &b_->plant.sensors);
  }
  void read_joint(size_t i, MapReader& j, const control::JointControlParams& module) override {
    const std::string jp = "joints[" + std::to_string(i) + "]";
    sim::JointPlantParams& pj = b_->plant.joints[i];
    b_->plant.n = static_cast<int>(i + 1);
    // Optional (default parallel): relative to the previous joint's axis.
    if (j.has("axis")) {
      pj.axis = read_enum<sim::JointAxis>(j, "axis");
      if (i == 0 && pj.axis != sim::JointAxis::kParallel) {
        fail(j.file(), jp + ".axis",
             "joint 1 turns about the base's horizontal axis: only 'parallel' (there is no "
             "previous joint to be perpendicular to)");
      }
    }
    read_entries(j, sim::joint_plant_param_table, &pj);
    pj.rotor_inertia_kgm2 = module.rotor_inertia_kgm2;
    pj.gear_ratio = module.gear_ratio;
    if (pj.link_com_m > pj.link_length_m) {
      std::ostringstream os;
      os << pj.link_com_m << " m is beyond the link's end (link_length_m " << pj.link_length_m
         << ")" << where(j.get("link_com_m"));
      fail(j.file(), jp + ".link_com_m", os.str());
    }
    read_table(MapReader(j.file(), jp + ".true_friction", j.get("true_friction")),
               sim::true_friction_param_table, &pj.friction);
  }
  void read_situation(const std::string& name, MapReader& m) override {
    b_->contacts[name] = read_contacts(m);
  }
  std::string check_controller(const control::JointControlParams& p) override {
    return validate_joint_control(p, family_margins_);
  }

 private:
  sim::BenchConfig* b_;
  bool family_margins_, estimates_optional_;
};

}  // namespace

bool load_bench(const std::string& path, sim::BenchConfig* out, std::string* error,
                const LoadOptions& options) {
  sim::BenchConfig b;
  BenchExtension ext(&b, options.family_margins, options.estimates_optional);
  if (!load_arm(path, &b, error, &ext)) return false;
  *out = std::move(b);
  return true;
}

const sim::Situation* load_bench_situation(const std::string& path, const std::string& situation,
                                           sim::BenchConfig* out, std::string* error) {
  return load_bench(path, out, error) ? find_situation(*out, situation, error) : nullptr;
}

}  // namespace mrm::config
