# SPDX-License-Identifier: Apache-2.0
# cli/: the programs' one argument layer (numbers with their physical range,
# paths checked before any work, choices, exit status 2 for every mistake).
# Programs link it; the firmware never does.
add_library(mrm_cli STATIC
  args.cc
  paths.cc
  parse.cc
)
target_include_directories(mrm_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_cli PUBLIC CLI11::CLI11)
