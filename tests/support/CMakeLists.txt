# SPDX-License-Identifier: Apache-2.0
# Shared test support. Defined before the other test folders (see
# tests/CMakeLists.txt), which link it.
include(${CMAKE_CURRENT_SOURCE_DIR}/require_deps.cmake)
#
# The allocation interposer (alloc_interposer.h): an OBJECT library, so its
# malloc/operator new definitions always land in the executable (a static
# archive member would never be pulled in). -fno-builtin is PUBLIC: the tests
# that count must not have malloc or new/delete pairs optimised away.
add_library(mrm_test_alloc_interposer OBJECT alloc_interposer.cc)
target_include_directories(mrm_test_alloc_interposer PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(mrm_test_alloc_interposer PUBLIC -fno-builtin)
target_link_libraries(mrm_test_alloc_interposer PUBLIC Threads::Threads ${CMAKE_DL_LIBS})

# The in-process CAN bus (inproc_bus.h): for unit tests and fast experiments
# only; the real proof runs on SocketCAN (hal/socketcan_port.h) on a vcan.
add_library(mrm_test_inproc_bus STATIC inproc_bus.cc)
target_include_directories(mrm_test_inproc_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_test_inproc_bus PUBLIC mrm_hal Threads::Threads)

# A real-time property test (tests/runtime/no_alloc, tests/sim_bus/no_alloc):
# the code on a hard-real-time path allocates nothing, takes no mutex and
# writes nothing from its thread. Each test is its own binary: it links the
# allocation interposer (allocator, operator new/delete and
# pthread_mutex_lock, counted per thread).
function(mrm_rt_test target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE mrm_runtime mrm_hal mrm_sim_bus mrm_bench_config
                        mrm_test_alloc_interposer GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  include(GoogleTest)
  gtest_discover_tests(${target} TEST_PREFIX "rt." DISCOVERY_TIMEOUT 30 ${ARGN})
endfunction()

# tools/run-tests.sh's check that no test skipped or went unrun.
add_test(NAME support.check_no_skips
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_no_skips_test.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_no_skips.py)
