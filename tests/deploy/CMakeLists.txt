# SPDX-License-Identifier: Apache-2.0
# Deployment: the systemd units (systemd-analyze verify), the Debian package
# installed into a scratch root running one arm on vcan0, the master's
# policies on vcan0 and the packages' lintian. The master's state machine
# without CAN: tests/master.
if(NOT TARGET mrm_master)
  return()
endif()

set(_d ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME deploy.systemd_verify COMMAND bash ${_d}/systemd_verify.sh ${PROJECT_BINARY_DIR})
set_tests_properties(deploy.systemd_verify PROPERTIES TIMEOUT 120)
add_test(NAME deploy.installed_arm
         COMMAND bash ${_d}/installed_arm.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 2)
set_tests_properties(deploy.installed_arm PROPERTIES LABELS hil TIMEOUT 300)
add_test(NAME deploy.master_policies
         COMMAND bash ${_d}/master_policies.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.master_policies PROPERTIES LABELS hil TIMEOUT 300)
# The packages pass lintian, are split as deploy/README.md says and carry
# their manual pages (no CAN: runs the mrm-package target, then lintian).
add_test(NAME deploy.package_lintian
         COMMAND bash ${_d}/package_lintian.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.package_lintian PROPERTIES TIMEOUT 300)
