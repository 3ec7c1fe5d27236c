# SPDX-License-Identifier: Apache-2.0
# The second control law (second_law.py, from docs/control-law.md alone)
# against the firmware's COMMANDs in every golden trace (tests/data), and its
# sharpness: each documented detail it is told to get wrong must disagree.
mrm_require_python_modules("tests/second_law" MRM_SECOND_LAW_PYTHON numpy=python3-numpy
                           yaml=python3-yaml)
set(_law ${CMAKE_CURRENT_SOURCE_DIR}/second_law.py)
set(_bench ${PROJECT_SOURCE_DIR}/config/bench_2joint.yaml)
foreach(_sit IN ITEMS delighting sadness fusion)
  foreach(_ctl IN ITEMS adrc baseline-sgn baseline-sat)
    add_test(NAME second_law.${_sit}_${_ctl}
             COMMAND ${MRM_SECOND_LAW_PYTHON} ${_law} ${_bench}
                     ${PROJECT_SOURCE_DIR}/tests/data/${_sit}_${_ctl}.log ${_sit} ${_ctl})
  endforeach()
endforeach()
add_test(NAME second_law.sharpness
         COMMAND ${MRM_SECOND_LAW_PYTHON} ${_law} --sharpness ${_bench}
                 ${PROJECT_SOURCE_DIR}/tests/data/delighting_adrc.log delighting adrc)
