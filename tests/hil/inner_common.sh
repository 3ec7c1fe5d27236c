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
  for ((i = 0; i < $3 * 20; ++i)); do
    grep -q "$2" "$1" 2>/dev/null && return 0
    sleep 0.05  # poll: the file, until the line is in it
  done
  echo "no '$2' in $1 within $3 s" >&2
  return 1
}
# Raw CAN sockets bound in this kernel (its receive lists): one more than
# before is a candump that sees every frame from now on.
can_receivers() { cat /proc/net/can/rcvlist_* 2>/dev/null | grep -c ' raw$'; }
wait_for_receiver() {  # BEFORE SECONDS: until more sockets than BEFORE are bound
  local i
  for ((i = 0; i < $2 * 20; ++i)); do
    (($(can_receivers) > $1)) && return 0
    sleep 0.05  # poll: the kernel's receive list, until the new socket is in it
  done
  echo "no new CAN socket bound within $2 s" >&2
  return 1
}
# The counter of the last SYNC in a candump -L log (0 if none yet).
last_sync() {  # LOG
  local d
  d=$(grep -o ' 080#[0-9A-Fa-f]\{8\}' "$1" 2>/dev/null | tail -n 1)
  d=${d#* 080#}
  [ -n "$d" ] || { echo 0; return; }
  echo $((16#${d:6:2}${d:4:2}${d:2:2}${d:0:2}))
}
wait_for_sync() {  # LOG COUNTER SECONDS: until the log holds a SYNC >= COUNTER
  local i
  for ((i = 0; i < $3 * 20; ++i)); do
    (($(last_sync "$1") >= $2)) && return 0
    sleep 0.05  # poll: the bus log, until the SYNC is in it
  done
  echo "no SYNC >= $2 in $1 within $3 s (last $(last_sync "$1"))" >&2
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
