# SPDX-License-Identifier: Apache-2.0
# The linearised closed loop of one joint (analysis, validation, docs): not on
# the real-time path.
add_library(mrm_loop_analysis STATIC closed_loop_model.cc elastic_loop_model.cc friction_drift.cc
                                  noise_gain.cc)
target_include_directories(mrm_loop_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_loop_analysis PUBLIC mrm_control Eigen3::Eigen)
