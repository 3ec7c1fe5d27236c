#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs INSIDE tools/with-vcan (called by bus_bridge.sh): candump -l and
# mrm-bridge listen on vcan0, the npm Foxglove client subscribes to every
# channel and the misbehaving clients try their tricks, while
# `mrm-lab run --bus vcan0` runs the bench. Then the bus goes quiet, the
# client and the bridge are stopped and write what they got.
# Usage: bridge_inner.sh BUILD SRC CFG DURATION_S OUT
set -u -o pipefail
BUILD=$1 SRC=$2 CFG=$3 DUR=$4 OUT=$5
source "$(dirname "$0")/inner_common.sh"
cd "$OUT" || exit 2
ip link set lo up 2>/dev/null  # UML's loopback, for the WebSocket
candump -d -r 4194304 -l vcan0 >/dev/null 2>&1 &
dump=$!
pids+=($dump)
"$BUILD/mrm-bridge" --config "$CFG" --situation delighting --can vcan0 --port 0 \
  --stats "$OUT/bridge.json" --mcap "$OUT/bridge.mcap" \
  >"$OUT/bridge.txt" 2>"$OUT/bridge.err" &
bridge=$!
pids+=($bridge)
wait_for_line "$OUT/bridge.txt" "serving" 20 || { cat "$OUT/bridge.err"; exit 1; }
port=$(sed -n 's/.*ws:\/\/[0-9.]*:\([0-9]*\).*/\1/p' "$OUT/bridge.txt")
node "$SRC/tests/npm/bridge_client.js" "ws://127.0.0.1:$port" "$OUT/client.json" >"$OUT/client.txt" 2>&1 &
client=$!
pids+=($client)
wait_for_line "$OUT/client.txt" "subscribed" 30 || { cat "$OUT/client.txt"; exit 1; }
node "$SRC/tests/npm/bad_clients.js" "ws://127.0.0.1:$port" >"$OUT/bad_clients.txt" 2>&1 &
bad=$!
pids+=($bad)
"$BUILD/mrm-lab" run --config "$CFG" --situation delighting --controller adrc \
  --duration "$DUR" --bus vcan0 --quiet --out "$OUT/run" >"$OUT/run.txt" 2>&1
rc=$?
# The CPU of the bench's own processes (mrm-lab and its children: mrm-sim,
# mrm-master, the mrm-joint processes), for the bridge's cost as a ratio.
times >"$OUT/times.txt"
wait $bad
echo "bad_clients exit $?" >>"$OUT/bad_clients.txt"
log=$(ls candump-*.log 2>/dev/null | head -n 1)
wait_log_drained "$log"  # candump lags the bus under load
# The client catches up: it takes every frame candump logged, then a status
# that says the bus is quiet (it may lag the bus by many seconds in UML).
grep -c '^(' "$log" >"$OUT/client.json.frames"
kill -USR1 "$client"; wait "$client"
kill -TERM "$bridge"; wait "$bridge"
kill -TERM "$dump"; wait "$dump"
pids=()
exit $rc
