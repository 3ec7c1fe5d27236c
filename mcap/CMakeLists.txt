# SPDX-License-Identifier: Apache-2.0
# mrm_mcap: an MCAP file writer (the format's record layout, uncompressed
# chunks, CRC32 from zlib, a summary section with indexes). No project
# dependencies; trace/ feeds it the decoded frames. Tests in tests/mcap.
find_package(ZLIB REQUIRED)
add_library(mrm_mcap STATIC mcap_writer.cc)
target_include_directories(mrm_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(mrm_mcap PUBLIC cxx_std_17)
target_link_libraries(mrm_mcap PRIVATE ZLIB::ZLIB)
