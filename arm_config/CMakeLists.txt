# SPDX-License-Identifier: Apache-2.0
# mrm_arm_config: the arm's deployment configuration (arm_config.h), its
# strict YAML loader, and where a program finds its file. Links no simulator:
# mrm-joint and mrm-master deploy with it.
add_library(mrm_arm_config STATIC arm_config.cc arm_loader.cc config_search.cc yaml_reader.cc
            key_file.cc epoch_file.cc)
target_include_directories(mrm_arm_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_arm_config PUBLIC mrm_module mrm_control yaml-cpp)
