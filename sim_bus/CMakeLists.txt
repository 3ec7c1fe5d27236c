# SPDX-License-Identifier: Apache-2.0
# The simulated bench: plant, sensors, human-contact disturbances, metrics and
# the in-process lock-step runner. Stands in for the QPIDe board and amplifier.
add_library(mrm_sim_bus STATIC
  chain_dynamics.cc
  csv_writer.cc
  disturbance.cc
  random_contacts.cc
  lockstep_runner.cc
  metrics.cc
  metrics_report.cc
  modules_only.cc
  plant.cc
  plant_friction.cc
  plant_integrators.cc
  plant_params.cc
  plant_rigid.cc
  plant_spring.cc
  shortest_double.cc
  sim_endpoint.cc
  bench_auth.cc
  simulated_modules.cc
  torque_need.cc
)
target_include_directories(mrm_sim_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_sim_bus PUBLIC mrm_master mrm_arm_config mrm_control mrm_module mrm_protocol Eigen3::Eigen)
# Dragonbox (libfmt) for the time series' numbers (shortest_double.h).
target_link_libraries(mrm_sim_bus PRIVATE fmt::fmt)
