# SPDX-License-Identifier: Apache-2.0
# The tree is the architecture: the deployed programs link no simulator, and
# the build's own graph has no folder cycle, no arrow into a program, every
# library named after its folder, and the README's folder map matches the tree.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.deployed_links_no_simulator
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deployed_symbols.sh $<TARGET_FILE:mrm-joint>
                 $<TARGET_FILE:mrm-master>)
add_test(NAME architecture.folder_graph
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/folder_graph.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/graph)
set_tests_properties(architecture.folder_graph PROPERTIES TIMEOUT 300)
