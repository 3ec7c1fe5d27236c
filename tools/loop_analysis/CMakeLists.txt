# The linearised closed loop of one joint (analysis, validation, docs): not on
# the real-time path.
add_library(mrm_loop_analysis STATIC closed_loop_model.cc)
target_include_directories(mrm_loop_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_loop_analysis PUBLIC mrm_control Eigen3::Eigen)

add_executable(mrm-loop-analysis main.cc)
target_link_libraries(mrm-loop-analysis PRIVATE mrm_loop_analysis mrm_config CLI11::CLI11)
set_target_properties(mrm-loop-analysis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
