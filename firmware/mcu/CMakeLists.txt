# SPDX-License-Identifier: Apache-2.0
# The Cortex-M7 images (MRM_MCU=ON, the `mcu` preset; README.md here):
#   mrm-mcu-replay.elf   the golden traces through the firmware, every COMMAND
#                        compared (needs MRM_MCU_VECTORS, written by the host's
#                        mrm-mcu-vectors; tests/mcu runs it in QEMU)
#   mrm-mcu-sizes.elf    the same code without the recorded frames: the
#                        firmware's flash and RAM (arm-none-eabi-size)
#   mcu-no-heap-probe    a program that calls malloc and new: its link must fail
#
# mrm_mcu_replay (both builds): the replay itself, which the host's
# mrm-mcu-vectors runs on a trace before it writes the MCU's table.
add_library(mrm_mcu_replay STATIC replay.cc)
target_include_directories(mrm_mcu_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_mcu_replay PUBLIC mrm_module)
target_compile_options(mrm_mcu_replay PRIVATE -fno-exceptions -fno-rtti -ffp-contract=off)
if(NOT MRM_MCU)
  return()
endif()

set(MRM_MCU_VECTORS "" CACHE FILEPATH "generated replay table (mrm-mcu-vectors --out)")

# No heap: every allocation entry point is wrapped to an undefined symbol.
set(_mrm_alloc malloc calloc realloc free _malloc_r _calloc_r _realloc_r _free_r memalign
    _memalign_r aligned_alloc posix_memalign _sbrk _sbrk_r
    _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZnwjSt11align_val_t
    _ZnajSt11align_val_t _ZnwjSt11align_val_tRKSt9nothrow_t _ZnajSt11align_val_tRKSt9nothrow_t)
set(MRM_MCU_NO_HEAP_FLAGS "")
foreach(_s IN LISTS _mrm_alloc)
  list(APPEND MRM_MCU_NO_HEAP_FLAGS "-Wl,--wrap=${_s}")
endforeach()

add_library(mrm_mcu_runtime STATIC startup.cc semihosting.cc no_heap.cc)
target_include_directories(mrm_mcu_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_options(mrm_mcu_runtime INTERFACE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld
                    ${MRM_MCU_NO_HEAP_FLAGS})

function(mrm_mcu_image name vectors)
  add_executable(${name} replay_main.cc ${vectors})
  target_link_libraries(${name} PRIVATE -Wl,--whole-archive mrm_mcu_runtime -Wl,--no-whole-archive
                        mrm_mcu_replay mrm_module mrm_auth mrm_control mrm_protocol)
  target_link_options(${name} PRIVATE -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                        LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
endfunction()

mrm_mcu_image(mrm-mcu-sizes no_vectors.cc)
if(MRM_MCU_VECTORS)
  mrm_mcu_image(mrm-mcu-replay ${MRM_MCU_VECTORS})
endif()

# Not built by default: tests/mcu builds it and expects the link to fail.
add_executable(mcu-no-heap-probe EXCLUDE_FROM_ALL no_heap_probe.cc)
target_link_libraries(mcu-no-heap-probe PRIVATE -Wl,--whole-archive mrm_mcu_runtime
                      -Wl,--no-whole-archive)
