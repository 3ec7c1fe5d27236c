add_executable(mrm-sim main.cc)
target_link_libraries(mrm-sim PRIVATE mrm_sim mrm_hal mrm_arm_ports mrm_config mrm_report CLI11::CLI11)
set_target_properties(mrm-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
