#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs INSIDE tools/with-vcan (called by bus_candump.sh): candump -l records
# vcan0 while `mrm-lab run --bus vcan0` runs the bench.
# Usage: interop_inner.sh BUILD CFG DURATION_S OUT
set -u -o pipefail
BUILD=$1 CFG=$2 DUR=$3 OUT=$4
cd "$OUT" || exit 2
source "$(dirname "$0")/inner_common.sh"
# -l writes candump-<date>.log in the working directory: the log format
# canplayer reads, with absolute timestamps. In UML on a busy host candump can
# be descheduled long enough to overflow the default socket buffer (~50 of
# 15000 frames lost in a first try): -r gives it 4 MiB, -d logs any drop as a
# DROPCOUNT line so a loss is never silent.
before=$(can_receivers)
candump -d -r 4194304 -l vcan0 >/dev/null 2>&1 &
dump=$!
trap 'kill -TERM $dump 2>/dev/null; wait $dump 2>/dev/null' EXIT
# candump has bound its socket before the first frame.
wait_for_receiver "$before" 30 || exit 1
"$BUILD/mrm-lab" run --config "$CFG" --situation delighting --controller adrc \
  --duration "$DUR" --bus vcan0 --quiet --out "$OUT/run" >"$OUT/run.txt" 2>&1
rc=$?
# Under load candump lags behind the bus: stop it (the EXIT trap) only once
# its log has stopped growing for 1 s, i.e. it has drained its socket
# (a fixed 0.3 s lost the last frames of a run on a loaded host).
log=$(ls candump-*.log 2>/dev/null | head -n 1)
last=-1
for i in $(seq 60); do
  size=$(stat -c %s "$log" 2>/dev/null || echo 0)
  [ "$size" = "$last" ] && break
  last=$size
  sleep 1  # poll: the log's size, until it stops growing (candump has drained its socket)
done
exit $rc
