#!/usr/bin/env bash
# Runs INSIDE tools/with-vcan (called by bus_inject.sh): the bench as separate
# processes (two mrm-joint, then mrm-sim) plus candump, and cansend injecting
# bad frames while the run is going. Leaves stats and logs in OUT.
# Usage: inject_inner.sh BUILD CFG DURATION_S OUT
set -u -o pipefail
BUILD=$1 CFG=$2 DUR=$3 OUT=$4
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A recording of the two ids whose real frames are replayed (stale counter)
# or corrupted (bad CRC): joint 1's SENSOR and joint 2's COMMAND.
candump -L vcan0,181:7FF,202:7FF >"$OUT/cap.log" 2>/dev/null &
pids+=($!)
for j in 1 2; do
  "$BUILD/mrm-joint" --joint $j --can vcan0 --config "$CFG" --situation delighting \
    --controller adrc --stats "$OUT/joint$j.json" >"$OUT/joint$j.log" 2>&1 &
  pids+=($!)
done
"$BUILD/mrm-sim" --can vcan0 --config "$CFG" --situation delighting --controller adrc \
  --duration "$DUR" --out "$OUT" --quiet --stats "$OUT/sim.json" >"$OUT/sim.log" 2>&1 &
sim=$!

# The last recorded frame of an id with its protocol length (hex digits), as
# "id#data": a real frame, not one of ours.
last_frame() { grep -E " $1#[0-9A-F]{$2}\$" "$OUT/cap.log" | tail -n 1 | awk '{print $3}'; }
# The same frame with its last byte (the E2E CRC) inverted.
bad_crc() {
  local f=$1 data=${1#*#}
  printf '%s#%s%02X' "${f%%#*}" "${data:0:${#data}-2}" $((0x${data: -2} ^ 0xFF))
}
inject() { cansend vcan0 "$1" && echo "$2 $1" >>"$OUT/injected.txt"; }

# The cycle the bench is at: candump recorded two frames per cycle.
cycle_now() { echo $(($(wc -l <"$OUT/cap.log") / 2)); }
# Two rounds at fixed simulated times (a round spans ~100-300 cycles in UML):
# one early, one inside the metrics window (t >= 5 s). Inside a round the
# injections are spaced by tens of cycles, so at most one cycle in a row goes
# without a valid sample (the joint faults after 3: safety.sensor_fault_cycles).
: >"$OUT/injected.txt"
for at in 1500 4000; do
  while (($(cycle_now) < at)); do
    kill -0 "$sim" 2>/dev/null || break 2
    sleep 0.05
  done
  # (Starting cansend and the grep pipelines takes tens of ms in UML: spacing.)
  inject "181#0011223344" sensor_bad_length                  # 5 bytes on an 8-byte id
  inject "$(bad_crc "$(last_frame 181 16)")" sensor_bad_crc
  inject "$(last_frame 181 16)" sensor_stale                 # a real frame again: old alive counter
  inject "123#DEADBEEF" unknown_id                           # no such message on this bus
  inject "$(bad_crc "$(last_frame 202 10)")" command_bad_crc  # another joint's COMMAND id
  inject "$(last_frame 202 10)" command_stale                # joint 2's command replayed
done
# Every injection must have landed while the bench was running.
kill -0 "$sim" 2>/dev/null && echo "sim_running_after_injection" >>"$OUT/injected.txt"
wait "$sim"
rc=$?
echo "mrm-sim exit $rc" >>"$OUT/sim.log"
exit $rc
