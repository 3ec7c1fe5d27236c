# SPDX-License-Identifier: Apache-2.0
# mrm_identify: a module identified from a candump trace alone (friction,
# torque sensor bias, motor-side inertia by posture) by least squares, the
# controller section and report it writes, and the gains tuned from it.
add_library(mrm_identify STATIC trace_series.cc signal.cc friction_fit.cc identify_joint.cc
                             report.cc tuning.cc sensor_noise.cc)
target_include_directories(mrm_identify PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_identify PUBLIC mrm_trace mrm_loop_analysis mrm_bench_config mrm_protocol
                      Eigen3::Eigen)
