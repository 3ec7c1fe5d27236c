# SPDX-License-Identifier: Apache-2.0
# What a test needs from the machine is checked here, at configure time: a
# missing dependency is a configure error naming it and its Debian package
# (tools/setup-deps.sh installs them all), never a test that is silently not
# registered or that skips at run time (tests/support/check_no_skips.py).
# Components left out on purpose (MRM_SKIP_COMPONENTS) do not call these.

# mrm_require_programs(<what needs them> <program>=<package> ...)
function(mrm_require_programs what)
  set(_missing)
  foreach(_pair IN LISTS ARGN)
    string(REPLACE "=" ";" _pp "${_pair}")
    list(GET _pp 0 _prog)
    list(GET _pp 1 _pkg)
    string(MAKE_C_IDENTIFIER "MRM_PROG_${_prog}" _var)
    find_program(${_var} ${_prog} PATHS /usr/sbin /sbin)
    if(NOT ${_var})
      list(APPEND _missing "${_prog} (Debian ${_pkg})")
    endif()
  endforeach()
  if(_missing)
    list(JOIN _missing ", " _m)
    message(FATAL_ERROR "${what} needs ${_m}: run tools/setup-deps.sh")
  endif()
endfunction()

# Python 3, for the test scripts.
function(mrm_require_python what)
  find_package(Python3 COMPONENTS Interpreter)
  if(NOT Python3_Interpreter_FOUND)
    message(FATAL_ERROR "${what} needs Python 3 (Debian python3): run tools/setup-deps.sh")
  endif()
  set(Python3_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
endfunction()

# mrm_require_python_modules(<what needs them> <out var> <module>=<package> ...): a
# Python 3 that imports every module, into <out var>: the one find_package found,
# else Debian's /usr/bin/python3 (where the python3-* packages install, when
# another Python comes first on PATH). None: a configure error naming them.
function(mrm_require_python_modules what out)
  mrm_require_python("${what}")
  set(_mods)
  set(_named)
  foreach(_pair IN LISTS ARGN)
    string(REPLACE "=" ";" _pp "${_pair}")
    list(GET _pp 0 _mod)
    list(GET _pp 1 _pkg)
    list(APPEND _mods ${_mod})
    list(APPEND _named "${_mod} (Debian ${_pkg})")
  endforeach()
  list(JOIN _mods "," _imports)
  foreach(_py IN ITEMS "${Python3_EXECUTABLE}" /usr/bin/python3)
    if(EXISTS "${_py}")
      execute_process(COMMAND "${_py}" -c "import ${_imports}" RESULT_VARIABLE _rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(${out} "${_py}" PARENT_SCOPE)
        return()
      endif()
    endif()
  endforeach()
  list(JOIN _named ", " _m)
  message(FATAL_ERROR "${what} needs the Python modules ${_m} in ${Python3_EXECUTABLE} or "
                      "/usr/bin/python3: run tools/setup-deps.sh")
endfunction()

# What tools/with-vcan needs to give a test vcan0: can-utils and iproute2
# always; on a kernel without CAN (no /proc/net/can) User-mode Linux and its
# CAN modules too (tools/with_vcan_uml.sh checks the same at run time).
function(mrm_require_with_vcan what)
  mrm_require_programs("${what} (tools/with-vcan)" candump=can-utils cansend=can-utils
                       canplayer=can-utils ip=iproute2 insmod=kmod)
  if(EXISTS /proc/net/can)
    return()
  endif()
  set(_uml "$ENV{WITH_VCAN_UML}")
  if(NOT _uml)
    set(_uml /usr/bin/linux.uml)
  endif()
  set(_mods "$ENV{WITH_VCAN_MODULES_ROOT}")
  if(NOT _mods)
    set(_mods /usr/lib/uml/modules)
  endif()
  file(GLOB _vcan "${_mods}/*/kernel/drivers/net/can/vcan.ko")
  if(NOT EXISTS "${_uml}" OR NOT _vcan)
    message(FATAL_ERROR "${what} needs vcan0: this kernel has no CAN (/proc/net/can), so "
                        "tools/with-vcan boots User-mode Linux, and ${_uml} or its vcan module "
                        "under ${_mods} is missing (Debian user-mode-linux): run "
                        "tools/setup-deps.sh")
  endif()
endfunction()
