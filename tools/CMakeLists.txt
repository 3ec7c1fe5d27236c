# Each subfolder with a CMakeLists.txt is one component owned by its folder.
file(GLOB _subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _subdirs)
foreach(_d IN LISTS _subdirs)
  # MRM_SKIP_COMPONENTS (a ;-list of folder names) leaves components out of a build.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt AND NOT _d IN_LIST MRM_SKIP_COMPONENTS)
    add_subdirectory(${_d})
  endif()
endforeach()

# `cmake --build build --target mrm-tools`: the commands only, without the tests
# (what the README's main command needs).
add_custom_target(mrm-tools)
foreach(_t mrm-lab mrm-sim mrm-joint mrm-trace mrm-master)
  if(TARGET ${_t})
    add_dependencies(mrm-tools ${_t})
  endif()
endforeach()
