# SPDX-License-Identifier: Apache-2.0
# mrm_candump: can-utils log lines (candump -l / -L, canplayer input) to and
# from mrm::CanFrame. For tools and tests (allocates); tests in tests/candump.
add_library(mrm_candump STATIC candump.cc)
target_include_directories(mrm_candump PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(mrm_candump PUBLIC cxx_std_17)
