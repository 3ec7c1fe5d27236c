# Installation and the Debian package.
#   cmake --build build --target package     -> build/mrm_<version>_<arch>.deb
#   sudo cmake --install build               -> the same files, unpackaged
#   DESTDIR=/tmp/root cmake --install build  -> into a scratch root
# Layout (prefix /usr unless CMAKE_INSTALL_PREFIX is given):
#   <prefix>/bin/mrm-*                        the programs
#   /etc/mrm/*.yaml                           the bench files (conffiles in the .deb)
#   <prefix>/lib/systemd/system/*.service     units with the real paths
#   <prefix>/share/mrm/mrm.dbc                the wire format for CAN tools
#   <prefix>/share/doc/mrm/                   README, license, changelog, deploy guide,
#                                             protocol, law
# The programs find /etc/mrm by the search order of
# arm_config/config_search.h; nothing points back at this source folder.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  # What the package installs to; GNUInstallDirs then puts config in /etc.
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "install prefix" FORCE)
endif()
set(CMAKE_INSTALL_DOCDIR share/doc/mrm CACHE PATH "documentation")
include(GNUInstallDirs)

set(MRM_CONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/mrm)
set(MRM_STATEDIR /var/lib/mrm)
# Not CMAKE_INSTALL_LIBDIR: that is multiarch on Debian, units are not.
set(MRM_UNITDIR lib/systemd/system)

set(_programs mrm-master mrm-joint mrm-sim mrm-lab mrm-trace mrm-loop-analysis)
foreach(_t IN LISTS _programs)
  if(TARGET ${_t})
    install(TARGETS ${_t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

set(_config_files bench_2joint.yaml chain_6joint.yaml conditions.yaml situations.yaml)
list(TRANSFORM _config_files PREPEND ${PROJECT_SOURCE_DIR}/config/ OUTPUT_VARIABLE _config_paths)
install(FILES ${_config_paths} DESTINATION ${MRM_CONFDIR})
install(FILES ${PROJECT_SOURCE_DIR}/config/mrm.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/mrm)

# The units, with the installed paths filled in (the .in files are the source).
set(BIN_DIR ${CMAKE_INSTALL_FULL_BINDIR})
set(CONFIG ${MRM_CONFDIR}/bench_2joint.yaml)
set(STATE_DIR ${MRM_STATEDIR})
set(DOC_DIR ${CMAKE_INSTALL_FULL_DOCDIR})
set(MRM_UNITS mrm-joint@.service mrm-master.service mrm-arm.target)
set(MRM_UNIT_OUT ${PROJECT_BINARY_DIR}/deploy/systemd)
foreach(_u IN LISTS MRM_UNITS)
  configure_file(systemd/${_u}.in ${MRM_UNIT_OUT}/${_u} @ONLY)
  install(FILES ${MRM_UNIT_OUT}/${_u} DESTINATION ${MRM_UNITDIR})
endforeach()
set(MRM_UNIT_OUT ${MRM_UNIT_OUT} PARENT_SCOPE)
set(MRM_UNITS ${MRM_UNITS} PARENT_SCOPE)

install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
              ${PROJECT_SOURCE_DIR}/CHANGELOG.md ${PROJECT_SOURCE_DIR}/firmware/DEVIATIONS.md
              ${PROJECT_SOURCE_DIR}/firmware/protocol/PROTOCOL.md
              ${PROJECT_SOURCE_DIR}/docs/control-law.md ${PROJECT_SOURCE_DIR}/docs/loop-analysis.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/deploy)

# ---- CPack: one Debian package ----------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME mrm)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "mrm-adrc maintainers <mrm@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "decentralized robust ADRC joint controllers, bus master and bench simulator on CAN")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_STRIP_FILES ON)  # debug info stays in the build tree
# Library dependencies read off the binaries (dpkg-shlibdeps, from dpkg-dev).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils")
# /etc/mrm/* are conffiles: an upgrade keeps the user's edits.
set(_conffiles "")
foreach(_f IN LISTS _config_files)
  string(APPEND _conffiles "${MRM_CONFDIR}/${_f}\n")
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/deploy/debian/conffiles "${_conffiles}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/deploy/debian/conffiles)
include(CPack)

# `cmake --build build --target mrm-package`: the programs only (not the
# tests, as `package` would build), then the .deb.
add_custom_target(mrm-package
  COMMAND ${CMAKE_CPACK_COMMAND} --config ${PROJECT_BINARY_DIR}/CPackConfig.cmake
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
  COMMENT "Debian package (CPack DEB)")
foreach(_t IN LISTS _programs)
  if(TARGET ${_t})
    add_dependencies(mrm-package ${_t})
  endif()
endforeach()
