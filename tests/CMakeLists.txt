# Shared test support first: the component folders link its targets.
add_subdirectory(support)
# Each subfolder with a CMakeLists.txt is one component owned by its folder.
file(GLOB _subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _subdirs)
foreach(_d IN LISTS _subdirs)
  # MRM_SKIP_COMPONENTS (a ;-list of folder names) leaves components out of a build.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt AND NOT _d STREQUAL "support"
     AND NOT _d IN_LIST MRM_SKIP_COMPONENTS)
    add_subdirectory(${_d})
  endif()
endforeach()
