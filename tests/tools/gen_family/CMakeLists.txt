# SPDX-License-Identifier: Apache-2.0
# tools/gen_family.py, the module family's generator (config/family).
mrm_require_python("tests/tools/gen_family")
# The committed bench files are what family.yaml generates (and no stale ones).
add_test(NAME family.generated
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/gen_family.py
                 --family ${PROJECT_SOURCE_DIR}/config/family/family.yaml --check)
# The generator refuses an infeasible member and a bad key, naming them.
add_test(NAME family.generator_refuses
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/generator_refuses.sh ${Python3_EXECUTABLE}
                 ${PROJECT_SOURCE_DIR})
# The documented command, without --family, finds config/family/family.yaml itself.
add_test(NAME family.generated_default_path
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/gen_family.py --check)
set_tests_properties(family.generated family.generator_refuses family.generated_default_path
                     PROPERTIES TIMEOUT 60)
