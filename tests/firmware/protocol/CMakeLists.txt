# SPDX-License-Identifier: Apache-2.0
# Protocol tests: codec, E2E, quantization, and the agreement between
# config/mrm.dbc (generated from firmware/protocol/wire_table.h) and the codec.
include(GoogleTest)

add_executable(protocol_tests
  codec_test.cc
  e2e_test.cc
  e2e_frames_test.cc
  quantize_test.cc
  dbc_agreement_test.cc
  fd_codec_test.cc
  motor_codec_test.cc
  contact_codec_test.cc
)
target_link_libraries(protocol_tests PRIVATE mrm_protocol mrm_dbc GTest::gtest_main)
target_compile_definitions(protocol_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(protocol_tests TEST_PREFIX "protocol." DISCOVERY_TIMEOUT 30)

# Own binary: it links the allocation interposer (tests/support) to count
# allocations around the calls.
add_executable(protocol_alloc_test alloc_test.cc)
target_link_libraries(protocol_alloc_test PRIVATE mrm_protocol mrm_test_alloc_interposer
                      GTest::gtest_main)
gtest_discover_tests(protocol_alloc_test TEST_PREFIX "protocol." DISCOVERY_TIMEOUT 30)
