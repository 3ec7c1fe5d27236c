#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs INSIDE tools/with-vcan (called by bus_duplicate_id.sh): the modules
# (mrm-sim --modules-only), the master, and the joints as processes on vcan0.
#   duplicate  two mrm-joint --joint 1 and one --joint 2;
#   blame      joints 1 and 2, joint 2 killed once the arm runs (the shipped
#              0.5 s SYNC and lock-step timeouts: joint 1's SYNC watchdog
#              fires before the master's node timeout).
# Exit codes, stats and logs in OUT/<case>/.
# Usage: duplicate_id_inner.sh BUILD CFG CFG_SHIPPED_TIMEOUTS OUT
set -u -o pipefail
BUILD=$1 CFG=$2 CFG_FAST=$3 OUT=$4
source "$(dirname "$0")/inner_common.sh"
joint() {  # CASE CFG N NAME
  "$BUILD/mrm-joint" --joint "$3" --can vcan0 --config "$2" --stats "$OUT/$1/$4.json" \
    >"$OUT/$1/$4.log" 2>&1 &
  pids+=($!)
  wait_for_line "$OUT/$1/$4.log" "up on vcan0" 20
}
mkdir -p "$OUT/duplicate" "$OUT/blame"
c=duplicate
candump -L vcan0 >"$OUT/$c/bus.log" 2>/dev/null &
pids+=($!)
"$BUILD/mrm-sim" --modules-only --can vcan0 --config "$CFG" --out "$OUT/$c" --quiet \
  --duration 600 --stats "$OUT/$c/sim.json" >"$OUT/$c/sim.log" 2>&1 &
pids+=($!)
wait_for_line "$OUT/$c/sim.log" "modules ready" 20 || exit 1
"$BUILD/mrm-master" run --can vcan0 --config "$CFG" --stats "$OUT/$c/master.json" \
  >"$OUT/$c/master.log" 2>&1 &
mpid=$!
joint $c "$CFG" 1 joint1a || exit 1
joint $c "$CFG" 1 joint1b || exit 1
joint $c "$CFG" 2 joint2 || exit 1
wait_for_line "$OUT/$c/master.log" "policy" 60 || exit 1
sleep 1
kill -TERM "$mpid"
wait "$mpid"; echo $? >"$OUT/$c/master.rc"
# Joint 2 is stopped by SIGHUP (a closed terminal): like SIGTERM, its
# torque-off frame and its stats, exit 128 + 1.
kill -HUP "${pids[-1]}"
wait "${pids[-1]}"; echo $? >"$OUT/$c/joint2.rc"
cleanup  # SIGTERM: each joint writes its stats

c=blame
"$BUILD/mrm-sim" --modules-only --can vcan0 --config "$CFG_FAST" --out "$OUT/$c" --quiet \
  --duration 600 --stats "$OUT/$c/sim.json" >"$OUT/$c/sim.log" 2>&1 &
pids+=($!)
wait_for_line "$OUT/$c/sim.log" "modules ready" 20 || exit 1
for j in 1 2; do joint $c "$CFG_FAST" $j joint$j || exit 1; done
victim=${pids[-1]}  # joint 2
"$BUILD/mrm-master" run --can vcan0 --config "$CFG_FAST" --stats "$OUT/$c/master.json" \
  >"$OUT/$c/master.log" 2>&1 &
mpid=$!
# Once the arm runs, joint 2 goes without a word (SIGKILL: no torque-off
# frame, no EMCY); then the master's verdict, and the master is stopped.
if wait_for_line "$OUT/$c/master.log" "arm operational" 60; then
  sleep 0.5 && kill -KILL "$victim" && wait "$victim" 2>/dev/null
  wait_for_line "$OUT/$c/master.log" "policy" 30 && sleep 1
fi
kill -TERM "$mpid"
wait "$mpid"
echo $? >"$OUT/$c/master.rc"
cleanup

# Nothing that pretends: mrm-sim without a master writes no metrics.json
# (exit 4); mrm-sim waiting for heartbeats that never come stops on SIGINT
# at once (exit 130), writing nothing.
mkdir -p "$OUT/nomaster" "$OUT/interrupted"
"$BUILD/mrm-sim" --modules-only --can vcan0 --config "$CFG" --out "$OUT/nomaster" --quiet \
  --wait-first-sync 1 >"$OUT/nomaster/sim.log" 2>&1
echo $? >"$OUT/nomaster/sim.rc"
"$BUILD/mrm-sim" --can vcan0 --config "$CFG" --out "$OUT/interrupted" --quiet --wait-joints 60 \
  >"$OUT/interrupted/sim.log" 2>&1 &
spid=$!
sleep 1
t0=$(date +%s%N)
kill -INT "$spid"
wait "$spid"; echo $? >"$OUT/interrupted/sim.rc"
echo $((($(date +%s%N) - t0) / 1000000)) >"$OUT/interrupted/stop_ms"
exit 0
