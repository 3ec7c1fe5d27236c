# SPDX-License-Identifier: Apache-2.0
# Sourced by the scripts that run INSIDE tools/with-vcan (tests/hil/*_inner.sh,
# tests/deploy/*_inner.sh): every process a script starts goes into `pids`,
# and on exit (or `cleanup` between cases) each gets SIGTERM and is waited
# for, so no process outlives its test in the VM.
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  pids=()
}
trap cleanup EXIT
trap 'exit 130' INT TERM
# Waits until FILE holds TEXT (a process's "ready" line), for SECONDS at most.
wait_for_line() {  # FILE TEXT SECONDS
  local i
  for ((i = 0; i < $3 * 20; ++i)); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.05; done
  echo "no '$2' in $1 within $3 s" >&2
  return 1
}
# Waits until FILE has stopped growing for 1 s (a logger such as candump has
# drained its socket), for 60 s at most.
wait_log_drained() {  # FILE
  local prev=-1 size tries=0
  while size=$(stat -c %s "$1" 2>/dev/null || echo 0); [[ $size != "$prev" ]] && ((tries++ < 60)); do
    prev=$size
    sleep 1
  done
}
