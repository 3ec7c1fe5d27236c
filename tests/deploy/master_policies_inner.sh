#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs INSIDE tools/with-vcan (called by master_policies.sh): the three cases,
# one after the other, each with fresh processes; exit codes and logs in
# OUT/<case>/.
# Usage: master_policies_inner.sh BUILD CFG OUT
set -u -o pipefail
BUILD=$1 CFG=$2 OUT=$3
source "$(dirname "$0")/../hil/inner_common.sh"
joint() {  # CASE N
  "$BUILD/mrm-joint" --joint "$2" --can vcan0 --config "$CFG" --stats "$OUT/$1/joint$2.json" \
    >"$OUT/$1/joint$2.log" 2>&1 &
  pids+=($!)
}
sim() {  # CASE ARGS...
  local c=$1
  shift
  "$BUILD/mrm-sim" --modules-only --can vcan0 --config "$CFG" --out "$OUT/$c" --quiet \
    --stats "$OUT/$c/sim.json" "$@" >"$OUT/$c/sim.log" 2>&1 &
  pids+=($!)
  wait_for_line "$OUT/$c/sim.log" "modules ready" 10
}
master() {  # CASE ARGS...
  local c=$1
  shift
  "$BUILD/mrm-master" run --can vcan0 --config "$CFG" --stats "$OUT/$c/master.json" "$@" \
    >"$OUT/$c/master.log" 2>&1 &
  mpid=$!
}

mkdir -p "$OUT/never_boots" "$OUT/dies" "$OUT/emcy"
# never_boots: joint 1 only.
joint never_boots 1
master never_boots --boot-timeout 2
wait "$mpid"; echo $? >"$OUT/never_boots/master.rc"
cleanup

# dies: the arm runs; joint 2 is killed outright. The bus is logged: the
# waits below count SYNC cycles on it.
before=$(can_receivers)
stdbuf -oL candump -L vcan0 >"$OUT/dies/bus.log" 2>"$OUT/dies/candump.err" &
pids+=($!)
wait_for_receiver "$before" 30 || exit 1
sim dies --duration 600 || exit 1
joint dies 1
joint dies 2
kill2=${pids[-1]}
master dies --node-timeout 1
wait_for_line "$OUT/dies/master.log" "arm operational" 60 || exit 1
# The arm runs 50 cycles operational before joint 2 dies.
wait_for_sync "$OUT/dies/bus.log" $(($(last_sync "$OUT/dies/bus.log") + 50)) 60 || exit 1
kill -KILL "$kill2"
wait "$kill2" 2>/dev/null
wait_for_line "$OUT/dies/master.log" "node 2: LOST" 30 || exit 1
# SYNC goes on for joint 1 (pre-operational): 20 more cycles after the one
# the master lost node 2 in (master_policies.sh asserts more than 10).
lost_at=$(sed -n 's/.*node 2: LOST (no frame for [0-9]* ms, cycle \([0-9]*\)).*/\1/p' \
  "$OUT/dies/master.log")
wait_for_sync "$OUT/dies/bus.log" $((lost_at + 20)) 60 || exit 1
kill -TERM "$mpid"
wait "$mpid"; echo $? >"$OUT/dies/master.rc"
cleanup

# emcy: bad CRC on joint 1's sensor frames for 4 cycles from cycle 300 (the
# fault latches after safety.sensor_fault_cycles = 3).
# The bus is logged (kernel stamps) so that a failure shows where the time went.
before=$(can_receivers)
candump -L vcan0 >"$OUT/emcy/bus.log" 2>"$OUT/emcy/candump.err" &
pids+=($!)
wait_for_receiver "$before" 30 || exit 1
sim emcy --duration 1 --inject-joint 1 --inject-from 300 --inject-cycles 4 --inject-kind crc ||
  exit 1
joint emcy 1
joint emcy 2
master emcy --duration 1
wait "$mpid"; echo $? >"$OUT/emcy/master.rc"
cleanup
exit 0
