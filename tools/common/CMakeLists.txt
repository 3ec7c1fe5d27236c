# Shared by the commands: config loading and validation (yaml-cpp).
add_library(mrm_config STATIC config_loader.cc config_search.cc)
target_include_directories(mrm_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_config PUBLIC mrm_sim mrm_loop_analysis yaml-cpp)

# The arm's bus(es) as one port (mrm-master, mrm-sim): hal/ + the bench's bus plan.
add_library(mrm_arm_ports STATIC arm_ports.cc)
target_include_directories(mrm_arm_ports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_arm_ports PUBLIC mrm_hal mrm_sim)
