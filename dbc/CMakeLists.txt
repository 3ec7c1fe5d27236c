# SPDX-License-Identifier: Apache-2.0
# mrm_dbc: a small DBC parser and signal decoder for tests and tools (not for
# the control path). config/mrm.dbc is written by mrm-wire-gen (tools/mrm_wire_gen).
add_library(mrm_dbc STATIC database.cc decode.cc parser.cc tokens.cc)
target_include_directories(mrm_dbc PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(mrm_dbc PUBLIC cxx_std_17)
