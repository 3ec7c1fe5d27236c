# SPDX-License-Identifier: Apache-2.0
# The firmware on the Cortex-M7 (firmware/mcu/README.md), label mcu: the
# cross build, the golden traces of every controller replayed in QEMU
# (mps2-an500), an altered frame that must fail, and a link that must fail
# on malloc/new. Skipped (exit 77) with a message where Debian's
# gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib
# or qemu-system-arm are missing (tools/setup-deps.sh installs them).
mrm_require_programs("tests/mcu" arm-none-eabi-g++=gcc-arm-none-eabi qemu-system-arm=qemu-system-arm)
set(_mcu_dir ${PROJECT_BINARY_DIR}/mcu)
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/mcu_test.sh)
set(_runs)
foreach(_sit delighting sadness fusion)
  foreach(_ctl adrc baseline-sgn baseline-sat)
    list(APPEND _runs "${_sit}:${_ctl}:${PROJECT_SOURCE_DIR}/tests/data/${_sit}_${_ctl}.log")
  endforeach()
endforeach()
string(REPLACE ";" "," _runs_arg "${_runs}")
add_test(NAME mcu.replay
         COMMAND ${_script} replay ${PROJECT_SOURCE_DIR} ${_mcu_dir} $<TARGET_FILE:mrm-mcu-vectors>
                 ${_runs_arg})
add_test(NAME mcu.altered_frame COMMAND ${_script} altered ${PROJECT_SOURCE_DIR} ${_mcu_dir})
add_test(NAME mcu.no_heap COMMAND ${_script} no-heap ${PROJECT_SOURCE_DIR} ${_mcu_dir})
# The README's figures as claims: stack, flash, RAM and instructions a cycle
# under the budgets of check_budgets.py.
mrm_require_python("mcu.budgets")
add_test(NAME mcu.budgets
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_budgets.py ${PROJECT_SOURCE_DIR}
                 ${_mcu_dir})
set_tests_properties(mcu.replay PROPERTIES FIXTURES_SETUP mcu_image)
set_tests_properties(mcu.altered_frame mcu.no_heap mcu.budgets PROPERTIES FIXTURES_REQUIRED mcu_image)
set_tests_properties(mcu.replay mcu.altered_frame mcu.no_heap mcu.budgets PROPERTIES
                     LABELS mcu SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK mcu_build)
