# mrm_arm_config: where a program finds its configuration (the search order).
add_library(mrm_arm_config STATIC config_search.cc)
target_include_directories(mrm_arm_config PUBLIC ${PROJECT_SOURCE_DIR})
