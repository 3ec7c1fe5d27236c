# SPDX-License-Identifier: Apache-2.0
#mrm_bench_config : a bench file(config/*.yaml) loaded and validated: the
# arm's part by arm_config, the simulated plant and contacts here, and the
# gains against the module family's margins (loop_analysis).
add_library(mrm_bench_config STATIC bench_loader.cc family_check.cc margin_cache.cc
            params_markdown.cc)
target_include_directories(mrm_bench_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_bench_config PUBLIC mrm_arm_config mrm_sim_bus mrm_loop_analysis)
# The margin cache's key: SHA-256 (margin_cache.h).
target_link_libraries(mrm_bench_config PRIVATE OpenSSL::Crypto)
