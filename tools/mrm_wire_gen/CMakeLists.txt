# SPDX-License-Identifier: Apache-2.0
# mrm-wire-gen: the DBC and PROTOCOL.md's tables from the one wire table.
find_package(fmt REQUIRED)
add_executable(mrm-wire-gen main.cc dbc_writer.cc protocol_tables.cc value_tables.cc)
target_include_directories(mrm-wire-gen PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm-wire-gen PRIVATE mrm_protocol fmt::fmt mrm_cli)
set_target_properties(mrm-wire-gen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
