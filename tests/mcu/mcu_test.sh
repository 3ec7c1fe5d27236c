#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# mcu_test.sh replay  SRC MCU_BUILD VECTORS_TOOL RUNS   (RUNS: S:C:TRACE,S:C:TRACE,...)
# mcu_test.sh altered SRC MCU_BUILD
# mcu_test.sh no-heap SRC MCU_BUILD
# replay: writes the golden traces as the image's table (mrm-mcu-vectors, which
# first reproduces them on the host), cross-builds firmware/ for the
# Cortex-M7 into MCU_BUILD and runs the replay image in QEMU: every COMMAND
# of every controller must equal the recorded one. altered: one recorded
# COMMAND bit flipped (through the image's command line): the image must
# report exactly that frame and fail. no-heap: a program calling malloc and new
# must fail to link. Exit 77 (ctest: skipped) where the packages are missing.
set -uo pipefail
mode=$1 src=$2 mcu=$3
missing=()
command -v arm-none-eabi-g++ >/dev/null || missing+=(gcc-arm-none-eabi)
if command -v arm-none-eabi-g++ >/dev/null; then
  lib=$(arm-none-eabi-g++ -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -print-file-name=libc_nano.a)
  [[ -f $lib ]] || missing+=(libnewlib-arm-none-eabi)
  echo '#include <cstdint>' | arm-none-eabi-g++ -x c++ -fsyntax-only - 2>/dev/null ||
    missing+=(libstdc++-arm-none-eabi-newlib)
fi
command -v qemu-system-arm >/dev/null || missing+=(qemu-system-arm)
if ((${#missing[@]})); then
  echo "SKIP: the Cortex-M7 test needs Debian's ${missing[*]} (tools/setup-deps.sh installs them)"
  exit 77
fi
image=$mcu/mrm-mcu-replay.elf
qemu() {  # QEMU's mps2-an500 (Cortex-M7), semihosting, 1 ns of virtual time per instruction
  timeout 300 qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0,sleep=off -kernel "$@"
}

case $mode in
  replay)
    tool=$4
    IFS=, read -r -a runs <<<"$5"
    mkdir -p "$mcu"
    args=()
    for r in "${runs[@]}"; do args+=(--run "$r"); done
    "$tool" --out "$mcu/replay_vectors.cc" "${args[@]}" || { echo "FAIL: mrm-mcu-vectors"; exit 1; }
    cmake -S "$src" -B "$mcu" --toolchain "$src/firmware/mcu/toolchain-cortex-m7.cmake" \
      -DMRM_MCU=ON -DMRM_WERROR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DMRM_MCU_VECTORS="$mcu/replay_vectors.cc" >"$mcu/configure.log" 2>&1 ||
      { cat "$mcu/configure.log"; echo "FAIL: cross configure"; exit 1; }
    cmake --build "$mcu" -j2 >"$mcu/build.log" 2>&1 ||
      { tail -40 "$mcu/build.log"; echo "FAIL: cross build"; exit 1; }
    arm-none-eabi-size "$mcu/mrm-mcu-sizes.elf" "$image"
    # Worst stack depth of the control path, from the compiler's call graph
    # (fails on recursion, a dynamic frame or an unresolved virtual call).
    python3 "$src/firmware/mcu/stack_depth.py" "$mcu" \
      --root 'JointModule::(hrt_handle_frame|hrt_run_cycle|hrt_on_sync_timeout)\(' \
      --indirect 'JointModule::(hrt_run_cycle|start_operation)\(=>(AdrcController|BaselineController)::(hrt_step|reset)\(' \
      --indirect 'JointModule::=>CapturePort::hrt_send\(' \
      --indirect 'mbedtls_cipher_update=>aes_crypt_ecb_wrap' >"$mcu/stack_depth.out" ||
      { cat "$mcu/stack_depth.out"; echo "FAIL: stack depth"; exit 1; }
    cat "$mcu/stack_depth.out"  # mcu.budgets reads it
    qemu "$image" >"$mcu/replay.out" 2>&1
    rc=$?
    cat "$mcu/replay.out"
    [[ $rc -eq 0 ]] || { echo "FAIL: the replay image exited $rc"; exit 1; }
    # Every controller's runs present and none differing (the image's own
    # verdict above, checked here against its lines).
    n=$(grep -c '^run .* 0 differing COMMAND frames' "$mcu/replay.out")
    [[ $n -eq $((2 * ${#runs[@]})) ]] ||
      { echo "FAIL: $n runs without a difference, expected $((2 * ${#runs[@]})) (2 joints per trace)"; exit 1; }
    for c in adrc baseline-sgn baseline-sat; do
      grep -q "^run .* $c: [1-9][0-9]* recorded" "$mcu/replay.out" || { echo "FAIL: no run of $c"; exit 1; }
    done
    echo PASS
    ;;
  altered)
    [[ -f $image ]] || { echo "FAIL: $image not built (mcu.replay)"; exit 1; }
    qemu "$image" -append "mutate=3:500" >"$mcu/altered.out" 2>&1
    rc=$?
    cat "$mcu/altered.out"
    [[ $rc -eq 1 ]] || { echo "FAIL: the image exited $rc on an altered frame, expected 1"; exit 1; }
    grep -q '^run 3 .* 1 differing COMMAND frames' "$mcu/altered.out" &&
      grep -q 'first difference: COMMAND #500 ' "$mcu/altered.out" &&
      grep -q ' 1 differing$' "$mcu/altered.out" ||
      { echo "FAIL: expected exactly COMMAND #500 of run 3 to differ"; exit 1; }
    echo PASS
    ;;
  no-heap)
    out=$(cmake --build "$mcu" --target mcu-no-heap-probe 2>&1)
    rc=$?
    echo "$out" | grep -E "undefined reference|error" | head -5
    [[ $rc -ne 0 ]] || { echo "FAIL: a program calling malloc and new linked"; exit 1; }
    grep -q "undefined reference to \`__wrap_malloc'" <<<"$out" &&
      grep -q "undefined reference to \`__wrap__Znwj'" <<<"$out" ||
      { echo "FAIL: the link failed, but not on malloc and new"; exit 1; }
    echo PASS
    ;;
  *)
    echo "mcu_test.sh: unknown mode '$mode' (replay, altered, no-heap)" >&2
    exit 2
    ;;
esac
