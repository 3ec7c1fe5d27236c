# SPDX-License-Identifier: Apache-2.0
# mrm_interaction_eval: the interaction evaluation (mrm-lab interaction): the
# momentum-observer baseline, the scoring of detected against true contact
# episodes, the runs over seeds, situations, modes and the family, the report.
add_library(mrm_interaction_eval STATIC momentum_observer.cc episodes.cc scoring.cc
                                        evaluation.cc report.cc)
target_include_directories(mrm_interaction_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_interaction_eval PUBLIC mrm_sweep mrm_sim_bus mrm_control)
