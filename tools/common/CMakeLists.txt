# Shared by the commands: config loading and validation (yaml-cpp).
add_library(mrm_config STATIC config_loader.cc config_search.cc)
target_include_directories(mrm_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_config PUBLIC mrm_sim mrm_loop_analysis yaml-cpp)
