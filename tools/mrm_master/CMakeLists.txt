# mrm-master: the arm's bus master (SYNC, NMT manager, heartbeat consumer,
# EMCY watch, status view). The state machine is a library for the tests.
add_library(mrm_master STATIC bus_master.cc master_loops.cc status_view.cc)
target_include_directories(mrm_master PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_master PUBLIC mrm_protocol mrm_runtime)

add_executable(mrm-master main.cc)
target_link_libraries(mrm-master PRIVATE mrm_master mrm_hal mrm_arm_ports mrm_config CLI11::CLI11)
set_target_properties(mrm-master PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
