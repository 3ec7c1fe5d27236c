# SPDX-License-Identifier: Apache-2.0
# Run by cpack before it stages the packages (CPACK_INSTALL_SCRIPTS; never by
# `cmake --install`): the manual pages and changelog.Debian.gz that
# `cmake --install` skips when absent (OPTIONAL) must be there, and each page
# newer than its program, so that no route to a .deb (`--target package`, a
# bare cpack) packages none or a stale one. The mrm-package target builds them.
include(${CPACK_MRM_PACKAGE_FILES})
foreach(_page _program IN ZIP_LISTS MRM_MAN_PAGES MRM_MAN_PROGRAMS)
  if(NOT EXISTS "${_page}" OR "${_program}" IS_NEWER_THAN "${_page}")
    message(FATAL_ERROR "${_page} is missing or older than ${_program}: "
                        "build the packages with `cmake --build <build> --target mrm-package`")
  endif()
endforeach()
foreach(_f IN LISTS MRM_REQUIRED_FILES)
  if(NOT EXISTS "${_f}")
    message(FATAL_ERROR "${_f} is missing: build the packages with "
                        "`cmake --build <build> --target mrm-package`")
  endif()
endforeach()
