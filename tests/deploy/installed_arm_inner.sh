#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs INSIDE tools/with-vcan (called by installed_arm.sh): the installed
# programs as the units start them (lock-step instead of --realtime: UML's
# 100 Hz timer cannot pace a 1 kHz loop), on vcan0 instead of can0.
# Usage: installed_arm_inner.sh BIN DURATION_S OUT   (MRM_CONFIG set)
set -u -o pipefail
BIN=$1 DUR=$2 OUT=$3
source "$(dirname "$0")/../hil/inner_common.sh"
"$BIN/mrm-sim" --modules-only --can vcan0 --situation delighting --controller adrc \
  --duration "$DUR" --out "$OUT" --quiet --stats "$OUT/sim.json" >"$OUT/sim.log" 2>&1 &
sim=$!
wait_for_line "$OUT/sim.log" "modules ready" 10 || exit 1
# The status view listens from before the start: it stops as soon as both
# nodes run, however short the run (a fixed window read the table after a
# fast run had ended: both pre-operational).
"$BIN/mrm-master" status --can vcan0 --until-running 2 --seconds 60 >"$OUT/status.txt" 2>&1 &
status=$!
pids+=($status)
joints=()
for j in 1 2; do
  "$BIN/mrm-joint" --joint $j --can vcan0 --stats "$OUT/joint$j.json" >"$OUT/joint$j.log" 2>&1 &
  joints+=($!)
  pids+=($!)
done
"$BIN/mrm-master" run --can vcan0 --lockstep --duration "$DUR" --boot-timeout 10 \
  --on-lost-node preop-all --on-fault preop-all --stats "$OUT/master.json" >"$OUT/master.log" 2>&1 &
master=$!
wait_for_line "$OUT/master.log" "arm operational" 30 || exit 1
wait "$status" || { echo "mrm-master status exit $?" >&2; exit 1; }
wait "$sim" || { echo "mrm-sim exit $?" >&2; exit 1; }
wait "$master" || { echo "mrm-master exit $?" >&2; exit 1; }
for p in "${joints[@]}"; do kill -TERM "$p"; done
# A joint stopped by SIGTERM exits 128 + 15 after its torque-off frame and
# its stats (the units' SuccessExitStatus); anything else is a failure.
for p in "${joints[@]}"; do
  rc=0
  wait "$p" || rc=$?
  ((rc == 143)) || { echo "mrm-joint exit $rc (want 143, stopped by SIGTERM)" >&2; exit 1; }
done
pids=()
