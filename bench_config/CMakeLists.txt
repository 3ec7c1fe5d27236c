# mrm_bench_config: a bench file (config/*.yaml) loaded and validated (yaml-cpp).
add_library(mrm_bench_config STATIC config_loader.cc)
target_include_directories(mrm_bench_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_bench_config PUBLIC mrm_arm_config mrm_sim_bus mrm_loop_analysis yaml-cpp)
