# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets (clang only; README.md here): the frame codec + E2E
# checks, the candump log parser, the DBC parser, the bench loader and the
# joint module's frame state machine. Built
# in the `asan` preset (MRM_FUZZ=ON), where everything already carries
# AddressSanitizer + UBSan; the libraries under test also get libFuzzer's
# coverage instrumentation here. Each target has a small seed corpus in
# corpus/<name>/ and a ctest `fuzz.<name>` (label fuzz) that runs it for
# MRM_FUZZ_SECONDS; inputs that once crashed are replayed by the unit tests
# in regressions/ (ctest fuzz.regressions.<name>).
option(MRM_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(NOT MRM_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MRM_FUZZ needs clang (libFuzzer): configure with the asan preset")
endif()
set(MRM_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz.<name> ctest runs its target")

# Coverage feedback from the code under test, not only from the harness.
foreach(_lib mrm_protocol mrm_candump mrm_dbc mrm_bench_config mrm_module mrm_control)
  target_compile_options(${_lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

set(_fuzz_libs_codec mrm_protocol)
set(_fuzz_libs_candump mrm_candump)
set(_fuzz_libs_dbc mrm_dbc)
set(_fuzz_libs_config mrm_bench_config)
set(_fuzz_libs_module mrm_module mrm_bench_config mrm_sim_bus)
# Longest seed + room: the shipped mrm.dbc is 27 KB, a bench file 5 KB.
set(_fuzz_flags_codec -max_len=128)
set(_fuzz_flags_candump -max_len=4096)
set(_fuzz_flags_dbc -max_len=32768)
set(_fuzz_flags_config -max_len=8192)
# A program of up to a few hundred operations (fuzz_module.cc).
set(_fuzz_flags_module -max_len=2048)
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh)
add_custom_target(mrm-fuzz)
foreach(_name codec candump dbc config module)
  add_executable(fuzz_${_name} fuzz_${_name}.cc)
  target_link_libraries(fuzz_${_name} PRIVATE ${_fuzz_libs_${_name}})
  target_compile_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${_name} PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(fuzz_${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  add_dependencies(mrm-fuzz fuzz_${_name})
  # Bounded run from the seeds; a crash fails the test and leaves the input
  # in the test's work dir (printed) to turn into a regression file.
  add_test(NAME fuzz.${_name}
           COMMAND bash ${_run} $<TARGET_FILE:fuzz_${_name}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_name} ${CMAKE_CURRENT_BINARY_DIR}/work_${_name}
                   ${MRM_FUZZ_SECONDS} ${_fuzz_flags_${_name}})
  set_tests_properties(fuzz.${_name} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()

# Inputs that once crashed a target (regressions/<name>/*), each run once by
# the target itself: deterministic and quick, so part of the asan unit run.
# The fix of each also has a unit test in the ordinary suite (docs/sanitizers.md).
foreach(_name codec candump dbc config module)
  file(GLOB _crashes ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${_name}/*)
  if(_crashes)
    add_test(NAME fuzz_regressions.${_name} COMMAND fuzz_${_name} ${_crashes})
    set_tests_properties(fuzz_regressions.${_name} PROPERTIES TIMEOUT 60)
  endif()
endforeach()
