# SPDX-License-Identifier: Apache-2.0
# The Debian packages, one per install component of ../CMakeLists.txt, with
# what Debian asks of a package: a copyright file (DEP-5), changelog.Debian.gz,
# a manual page per program, an extended description, and lintian overrides
# with their reasons (tests/deploy/package_lintian.sh holds them to it).
#   cmake --build build --target mrm-package
# builds the programs, their manual pages (help2man on each built program)
# and the changelog, then runs cpack. The manual pages and the changelog are
# built by that target only: `cmake --install` installs them when they are
# there (OPTIONAL), so it works after any build of the programs; cpack
# refuses to package without them (require_package_files.cmake).

# The version: upstream from project(), the Debian revision and the source
# name from the top entry of `changelog`, which must be for this version.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS changelog)
file(STRINGS changelog _top LIMIT_COUNT 1)
if(NOT _top MATCHES "^([a-z0-9][a-z0-9.+-]+) \\(([0-9][A-Za-z0-9.+~]*)-([A-Za-z0-9.+~]+)\\) ")
  message(FATAL_ERROR "deploy/debian/changelog: the first line is not "
                      "'SOURCE (UPSTREAM-REVISION) DISTRIBUTION; urgency=...': ${_top}")
endif()
set(_source ${CMAKE_MATCH_1})
set(_revision ${CMAKE_MATCH_3})
if(NOT CMAKE_MATCH_2 STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "deploy/debian/changelog's top entry is for ${CMAKE_MATCH_2}, "
                      "project() says ${PROJECT_VERSION}: add an entry (dch -v ${PROJECT_VERSION}-1)")
endif()

# ---- Files every package carries ---------------------------------------------
set(_gen ${CMAKE_CURRENT_BINARY_DIR})
set(_changelog_gz ${_gen}/changelog.Debian.gz)
add_custom_command(OUTPUT ${_changelog_gz}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/changelog ${_gen}/changelog.Debian
  COMMAND gzip -9nf ${_gen}/changelog.Debian
  DEPENDS changelog
  COMMENT "changelog.Debian.gz" VERBATIM)

# Manual pages: help2man on the built program (man_page.sh); the SEE ALSO
# section is shared.
set(MRM_ARM_DOC ${CMAKE_INSTALL_PREFIX}/${MRM_DOCDIR_arm})
configure_file(man_see_also.h2m.in ${_gen}/man_see_also.h2m @ONLY)
file(MAKE_DIRECTORY ${_gen}/man)
foreach(_c IN LISTS MRM_COMPONENTS)
  set(_pkg ${MRM_PACKAGE_${_c}})
  install(FILES copyright DESTINATION ${MRM_DOCDIR_${_c}} COMPONENT ${_c})
  install(FILES ${_changelog_gz} DESTINATION ${MRM_DOCDIR_${_c}} COMPONENT ${_c} OPTIONAL)
  install(FILES lintian-overrides DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/lintian/overrides
          RENAME ${_pkg} COMPONENT ${_c})
  foreach(_t IN LISTS MRM_PROGRAMS_${_c})
    if(NOT TARGET ${_t})
      continue()
    endif()
    set(_page ${_gen}/man/${_t}.1.gz)
    add_custom_command(OUTPUT ${_page}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man_page.sh $<TARGET_FILE:${_t}> ${PROJECT_VERSION}
              ${CMAKE_CURRENT_SOURCE_DIR}/changelog ${_gen}/man_see_also.h2m
              ${MRM_BENCH_FILE} ${CMAKE_INSTALL_PREFIX}/${MRM_DBC_DIR}/mrm.dbc ${_page}
      DEPENDS ${_t} man_page.sh changelog ${_gen}/man_see_also.h2m
      COMMENT "manual page ${_t}.1.gz (help2man)" VERBATIM)
    install(FILES ${_page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT ${_c} OPTIONAL)
    list(APPEND _man_pages ${_page})
    list(APPEND _man_programs $<TARGET_FILE:${_t}>)
  endforeach()
endforeach()
add_custom_target(mrm-package-files DEPENDS ${_changelog_gz} ${_man_pages})

# ---- CPack: one .deb per component -------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL ${MRM_COMPONENTS})
set(CPACK_PACKAGE_NAME ${_source})
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_DEBIAN_PACKAGE_RELEASE ${_revision})
set(CPACK_DEBIAN_PACKAGE_SOURCE ${_source})
set(CPACK_PACKAGE_CONTACT "mrm-adrc maintainers <maintainers@mrm-adrc.org>")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_STRIP_FILES ON)  # debug info stays in the build tree
# Library dependencies read off the binaries (dpkg-shlibdeps, from dpkg-dev).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# No package without what mrm-package-files builds: the script reads the list
# (file(GENERATE) fills in the programs' paths).
file(GENERATE OUTPUT ${_gen}/package_files.cmake CONTENT
"set(MRM_MAN_PAGES \"${_man_pages}\")
set(MRM_MAN_PROGRAMS \"${_man_programs}\")
set(MRM_REQUIRED_FILES \"${_changelog_gz}\")
")
set(CPACK_MRM_PACKAGE_FILES ${_gen}/package_files.cmake)
set(CPACK_INSTALL_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR}/require_package_files.cmake)
# The first line of a description is the synopsis (under 80 characters); CPack
# adds no other, as CPACK_PACKAGE_DESCRIPTION_SUMMARY stays unset.
set(CPACK_DEBIAN_ARM_PACKAGE_NAME ${MRM_PACKAGE_arm})
set(CPACK_DEBIAN_ARM_DESCRIPTION [=[ADRC joint controllers and CAN bus master of a modular robot arm
The programs and services that run one modular robot manipulator on a CAN
bus (SocketCAN): one controller process per joint module and a bus master.
  * mrm-joint: one joint's decentralized robust ADRC controller (extended
    state observer, friction and torque feedback) on a fixed-rate real-time
    loop (SCHED_FIFO, locked memory, its own CPU);
  * mrm-master: the CANopen-style bus master (SYNC, NMT start in order,
    heartbeat and EMCY watch, every node pre-operational on a lost node or
    a fault), the nodes' status table and single NMT commands.

The systemd units mrm-arm.target, mrm-joint@.service and mrm-master.service
run the arm; its configuration is in /etc/mrm, the bus's frames in
/usr/share/mrm/mrm.dbc.]=])
set(CPACK_DEBIAN_ARM_PACKAGE_RECOMMENDS "can-utils")
# /etc/mrm/* are conffiles: an upgrade keeps the user's edits.
list(TRANSFORM MRM_CONFIG_FILES PREPEND ${MRM_CONFDIR}/ OUTPUT_VARIABLE _conffiles)
list(JOIN _conffiles "\n" _conffiles)
file(WRITE ${_gen}/conffiles "${_conffiles}\n")
set(CPACK_DEBIAN_ARM_PACKAGE_CONTROL_EXTRA ${_gen}/conffiles)

set(CPACK_DEBIAN_BENCH_PACKAGE_NAME ${MRM_PACKAGE_bench})
set(CPACK_DEBIAN_BENCH_DESCRIPTION [=[simulated bench, lab and trace tools for the mrm-arm controllers
The tools to develop and check the arm's controllers away from the arm.
  * mrm-sim: the simulated joint modules (plant, sensor boards, amplifiers)
    on a CAN bus, in lock-step with the bus master or in real time;
  * mrm-lab: runs the bench's situations against the controllers, in
    process or over the bus; sweeps over bench files; parameter tables;
  * mrm-trace: records, replays, decodes and analyzes candump logs of the
    joint bus, re-runs a joint's firmware over a trace, computes bus load;
  * mrm-loop-analysis: eigenvalues of one joint's linearised closed loop
    over the carried inertia and the friction model.

They read the arm's bench files in /etc/mrm and its DBC, from mrm-arm.]=])
# The bench files and the DBC are mrm-arm's; the same version reads them.
set(CPACK_COMPONENT_BENCH_DEPENDS arm)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
# mrm-lab sweep draws sweep.png with gnuplot.
set(CPACK_DEBIAN_BENCH_PACKAGE_RECOMMENDS "gnuplot-nox | gnuplot")
include(CPack)

# `cmake --build build --target mrm-package`: the programs (the manual pages
# depend on them), their manual pages and the changelog only, not the tests
# as `package` would build, then the .debs.
add_custom_target(mrm-package
  COMMAND ${CMAKE_CPACK_COMMAND} --config ${PROJECT_BINARY_DIR}/CPackConfig.cmake
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
  COMMENT "Debian packages (CPack DEB)")
add_dependencies(mrm-package mrm-package-files)
