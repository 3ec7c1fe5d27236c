#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs INSIDE tools/with-vcan (called by bus_inject.sh): the bench as separate
# processes (two mrm-joint, then mrm-sim) and mrm-trace inject sending bad
# frames at fixed SYNC counters while the run is going. Leaves stats and logs in OUT.
# Usage: inject_inner.sh BUILD CFG DURATION_S OUT
set -u -o pipefail
BUILD=$1 CFG=$2 DUR=$3 OUT=$4
source "$(dirname "$0")/inner_common.sh"

# The plan, paced on the bus's own SYNC (mrm-trace inject): two rounds at fixed
# cycles, one early and one inside the metrics window (t >= 5 s); inside a round
# the injections are 30 cycles apart, so at most one cycle in a row goes
# without a valid sample (the joint faults after 3: safety.sensor_fault_cycles).
# (cansend from a shell raced the bench: a process start inside user-mode Linux
# takes tens of ms, and a loaded host once ended the run before round two.)
# Joint 1's SENSOR 0x181: wrong length, bad CRC, replayed (stale alive counter);
# for mrm-sim: an unknown id, and joint 2's COMMAND 0x202 corrupted and replayed.
: >"$OUT/plan.txt"
for at in 1500 4000; do
  cat >>"$OUT/plan.txt" <<EOF
$at       sensor_bad_length 181#0011223344
$((at + 30))  sensor_bad_crc    badcrc:181
$((at + 60))  sensor_stale      replay:181
$((at + 90))  unknown_id        123#DEADBEEF
$((at + 120)) command_bad_crc   badcrc:202
$((at + 150)) command_stale     replay:202
EOF
done
"$BUILD/mrm-trace" inject "$OUT/plan.txt" --can vcan0 --log "$OUT/injected.txt" \
  2>"$OUT/inject.log" &
inj=$!
pids+=($inj)
wait_for_line "$OUT/inject.log" listening 20 || { cat "$OUT/inject.log" >&2; exit 1; }
for j in 1 2; do
  "$BUILD/mrm-joint" --joint $j --can vcan0 --config "$CFG" --situation delighting \
    --controller adrc --stats "$OUT/joint$j.json" >"$OUT/joint$j.log" 2>&1 &
  pids+=($!)
done
"$BUILD/mrm-sim" --can vcan0 --config "$CFG" --situation delighting --controller adrc \
  --duration "$DUR" --out "$OUT" --quiet --stats "$OUT/sim.json" >"$OUT/sim.log" 2>&1 &
sim=$!

wait "$inj"
echo "mrm-trace inject exit $?" >>"$OUT/inject.log"
# Every injection must have landed while the bench was running.
kill -0 "$sim" 2>/dev/null && echo "sim_running_after_injection" >>"$OUT/injected.txt"
wait "$sim"
rc=$?
echo "mrm-sim exit $rc" >>"$OUT/sim.log"
exit $rc
