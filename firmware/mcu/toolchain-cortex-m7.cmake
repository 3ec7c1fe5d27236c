# SPDX-License-Identifier: Apache-2.0
# CMake toolchain file: ARM Cortex-M7 with the double-precision FPU, Debian's
# gcc-arm-none-eabi + libnewlib-arm-none-eabi (+ libstdc++-arm-none-eabi-*).
# Used by the `mcu` preset (CMakePresets.json) with MRM_MCU=ON, which builds
# only firmware/ and the images of firmware/mcu (README.md there).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
# No OS to run a test executable on: CMake's compiler checks build a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(_mrm_cpu "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
# -ffp-contract=off: the M7 has VFMA.F64, x86-64 (baseline) has no FMA: no
# fusion on either, so both round every product as the source says.
set(_mrm_common "${_mrm_cpu} -ffunction-sections -fdata-sections -ffp-contract=off")
set(CMAKE_C_FLAGS_INIT "${_mrm_common}")
# No exceptions, no RTTI; statics without guard or atexit (no threads, never exit).
set(CMAKE_CXX_FLAGS_INIT
    "${_mrm_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_mrm_cpu} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
