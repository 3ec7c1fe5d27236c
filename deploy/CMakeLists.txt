# SPDX-License-Identifier: Apache-2.0
# Installation and the Debian packages.
#   cmake --build build --target mrm-package -> build/mrm-arm_<version>_<arch>.deb
#                                               and build/mrm-bench_<version>_<arch>.deb
#   sudo cmake --install build               -> the same files, unpackaged
#   DESTDIR=/tmp/root cmake --install build  -> into a scratch root
# Two install components, one Debian package each (debian/):
#   arm    what runs on the arm: mrm-joint, mrm-master, the systemd units,
#          /etc/mrm, the DBC, the guides                    -> mrm-arm
#   bench  the bench tools: mrm-sim, mrm-lab, mrm-trace,
#          mrm-loop-analysis                                -> mrm-bench
# Layout (prefix /usr unless CMAKE_INSTALL_PREFIX is given):
#   <prefix>/bin/mrm-*                        the programs
#   /etc/mrm/*.yaml                           the bench files (conffiles in the .deb)
#   <prefix>/lib/systemd/system/*.service     units with the real paths
#   <prefix>/share/mrm/mrm.dbc                the wire format for CAN tools
#   <prefix>/share/man/man1/mrm-*.1.gz        manual pages (built by mrm-package)
#   <prefix>/share/doc/mrm-{arm,bench}/       README, guides, copyright, changelog
# The programs find /etc/mrm by the search order of
# arm_config/config_search.h; nothing points back at this source folder.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  # What the package installs to; GNUInstallDirs then puts config in /etc.
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "install prefix" FORCE)
endif()
include(GNUInstallDirs)

set(MRM_COMPONENTS arm bench)
set(MRM_PACKAGE_arm mrm-arm)
set(MRM_PACKAGE_bench mrm-bench)
set(MRM_PROGRAMS_arm mrm-joint mrm-master)
set(MRM_PROGRAMS_bench mrm-sim mrm-lab mrm-trace mrm-loop-analysis)
foreach(_c IN LISTS MRM_COMPONENTS)
  # Debian policy: a package's documents in /usr/share/doc/<package>.
  set(MRM_DOCDIR_${_c} ${CMAKE_INSTALL_DATAROOTDIR}/doc/${MRM_PACKAGE_${_c}})
  foreach(_t IN LISTS MRM_PROGRAMS_${_c})
    if(TARGET ${_t})
      install(TARGETS ${_t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ${_c})
    endif()
  endforeach()
endforeach()

set(MRM_CONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/mrm)
set(MRM_BENCH_FILE ${MRM_CONFDIR}/bench_2joint.yaml)
set(MRM_DBC_DIR ${CMAKE_INSTALL_DATADIR}/mrm)
set(MRM_STATEDIR /var/lib/mrm)
# Not CMAKE_INSTALL_LIBDIR: that is multiarch on Debian, units are not.
set(MRM_UNITDIR lib/systemd/system)

set(MRM_CONFIG_FILES bench_2joint.yaml chain_6joint.yaml conditions.yaml situations.yaml)
list(TRANSFORM MRM_CONFIG_FILES PREPEND ${PROJECT_SOURCE_DIR}/config/ OUTPUT_VARIABLE _config_paths)
install(FILES ${_config_paths} DESTINATION ${MRM_CONFDIR} COMPONENT arm)
install(FILES ${PROJECT_SOURCE_DIR}/config/mrm.dbc DESTINATION ${MRM_DBC_DIR} COMPONENT arm)

# The units, with the installed paths filled in (the .in files are the source).
set(BIN_DIR ${CMAKE_INSTALL_FULL_BINDIR})
set(CONFIG ${MRM_BENCH_FILE})
set(STATE_DIR ${MRM_STATEDIR})
set(DOC_DIR ${CMAKE_INSTALL_PREFIX}/${MRM_DOCDIR_arm})
set(_unit_out ${PROJECT_BINARY_DIR}/deploy/systemd)
foreach(_u IN ITEMS mrm-joint@.service mrm-master.service mrm-arm.target)
  configure_file(systemd/${_u}.in ${_unit_out}/${_u} @ONLY)
  install(FILES ${_unit_out}/${_u} DESTINATION ${MRM_UNITDIR} COMPONENT arm)
endforeach()

# The license is the package's copyright file and its history the Debian
# changelog (debian/); CHANGELOG.md stays with the source.
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/firmware/DEVIATIONS.md
              ${PROJECT_SOURCE_DIR}/firmware/protocol/PROTOCOL.md
              ${PROJECT_SOURCE_DIR}/docs/control-law.md
        DESTINATION ${MRM_DOCDIR_arm} COMPONENT arm)
install(FILES README.md DESTINATION ${MRM_DOCDIR_arm}/deploy COMPONENT arm)
install(FILES ${PROJECT_SOURCE_DIR}/docs/loop-analysis.md DESTINATION ${MRM_DOCDIR_bench}
        COMPONENT bench)

add_subdirectory(debian)
