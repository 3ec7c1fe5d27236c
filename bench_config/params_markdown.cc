// SPDX-License-Identifier: Apache-2.0
#include "bench_config/params_markdown.h"

#include <sstream>

#include "arm_config/arm_config.h"
#include "firmware/control/joint_params.h"
#include "firmware/interaction/interaction_params.h"
#include "firmware/module/safety_params.h"
#include "sim_bus/disturbance.h"
#include "sim_bus/plant_params.h"

namespace mrm::config {

namespace {

template <typename T>
void table_markdown(std::ostringstream& os, const control::ParamInfo<T>* t, size_t n) {
  const T defaults{};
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

// The table is fetched before its size is read (as two arguments of one call
// they would have no order).
template <typename T>
void table_markdown(std::ostringstream& os,
                    const control::ParamInfo<T>* (*table_of)(size_t*) noexcept) {
  size_t n = 0;
  const control::ParamInfo<T>* t = table_of(&n);
  table_markdown(os, t, n);
}

// "## title", an optional note, the table.
template <typename T>
void section(std::ostringstream& os, const char* title,
             const control::ParamInfo<T>* (*table_of)(size_t*) noexcept, const char* note = "") {
  os << "\n## " << title << "\n\n" << note << (*note ? "\n\n" : "");
  table_markdown(os, table_of);
}

}  // namespace

std::string joint_control_params_markdown() {
  std::ostringstream os;
  section(os, "The arm (bench `bench`)", arm::arm_param_table,
          "Also `name`, `conditions_file`, `situations_file`.");
  section(os, "Each joint's task (bench `joints[]`)", arm::arm_joint_param_table);
  section(os, "The bus (bench `bus`, optional)", arm::bus_param_table,
          "Also `format` (classic | fd) and `buses` (optional: a list of {interface, joints}).");
  section(os, "Each situation (situations.yaml `situations.*`)", arm::situation_param_table,
          "Also `condition` and `trajectories` (lists of sine terms, below), and the bench's "
          "`disturbance_bound_nm`, `handshakes`, `pulses`.");
  section(os, "A sine term of a trajectory", arm::sine_term_param_table,
          "Also `phase_rad` (optional, default 0).");
  section(os,
          "Joint controller (conditions.yaml `common` / `conditions.*`, bench "
          "`joints[].controller`; `rotor_inertia_kgm2` and `gear_ratio` in `joints[]`)",
          control::joint_control_param_table);
  section(os, "Joint module supervision (bench `safety`)", module::safety_param_table);
  section(os,
          "Contact monitor and yielding (bench `interaction`, optional, every joint; "
          "`joints[].interaction` over it; each key optional)",
          interaction::interaction_param_table);
  section(os, "Simulated plant (bench `plant`)", sim::plant_param_table,
          "Also in `plant`: `integrator` (optional: rk4 | rosenbrock2; "
          "default rk4), `substeps_per_cycle` (1..10000, integrator steps per control "
          "period).");
  section(os, "Friction drift of the simulated plant (bench `plant`, each key optional)",
          sim::friction_drift_param_table,
          "Every joint's whole true friction times a scale, linear in time from start to end "
          "over the ramp, then held; the defaults are no drift. The controller is not told.");
  section(os, "Simulated sensors (bench `sensors`)", sim::sensor_param_table);
  section(os, "Each simulated joint (bench `joints[]`)", sim::joint_plant_param_table,
          "Also in `joints[]`: `axis` (parallel | perpendicular, optional, to the previous "
          "joint's), `controller` (the controller table above), `true_friction` (below).");
  section(os, "True friction of each joint (bench `joints[].true_friction`)",
          sim::true_friction_param_table);
  section(os, "A handshake (situations.yaml `situations.*.handshakes[]`)",
          sim::handshake_param_table);
  section(os, "A pulse train: taps, beating (situations.yaml `situations.*.pulses[]`)",
          sim::pulse_train_param_table);
  return os.str();
}

}  // namespace mrm::config
