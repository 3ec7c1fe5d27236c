#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# replay_test.sh BUILD SRC DURATION_S
# The bridge without a bus (mrm-bridge --replay): a 6-joint CAN FD trace
# (mrm-trace synth, ending in the joints' SYNC-timeout EMCY, then a frame of
# an unknown id and one of a wrong length: refused, counted) served to
# @foxglove/ws-protocol's client on every channel while the misbehaving
# clients try theirs, as hil.bridge_chain6 does on vcan: every frame
# delivered (drop counter 0), every message valid against its schema and
# equal to `mrm-trace decode` of the trace, every shadow message in step, the
# bad clients refused and counted, and the bridge's --mcap recording valid
# under @mcap/core. MRM_BRIDGE_WRAP (e.g. "valgrind --tool=callgrind ...")
# runs the bridge under another program (tools/bridge-cost).
set -uo pipefail
BUILD=$1 SRC=$2 DUR=$3
npm=$SRC/tests/npm
[[ -d $npm/node_modules/@foxglove/ws-protocol ]] ||
  { echo "FAIL: $npm/node_modules lacks @foxglove/ws-protocol: run tools/setup-deps.sh"; exit 1; }
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait; rm -rf "$tmp"' EXIT
die() { echo "FAIL: $*"; for f in "$tmp"/*.txt; do echo "== $f"; tail -n 5 "$f"; done; exit 1; }
ready() {  # FILE TEXT: waits up to 120 s (valgrind starts slowly)
  for _ in $(seq 1200); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  die "no '$2' in $1"
}
cfg=$SRC/config/chain_6joint.yaml
log=$tmp/chain6.log
"$BUILD/mrm-trace" synth --config "$cfg" --situation delighting --duration "$DUR" \
  --end sync-timeout --out "$log" >/dev/null || die "synth"
last=$(tail -n 1 "$log" | sed 's/^(\([0-9]*\)\..*/\1/')
printf '(%s.900000) vcan0 123##1DEADBEEF\n(%s.900010) vcan0 181##10011\n' "$last" "$last" >>"$log"
# Exit 1: decode lists the two refused frames.
"$BUILD/mrm-trace" decode "$log" >"$tmp/decode.out"
[[ $? == 1 ]] || die "decode"
grep -c '^(' "$log" >"$tmp/client.json.frames"

# shellcheck disable=SC2086  # MRM_BRIDGE_WRAP is a command line
${MRM_BRIDGE_WRAP:-} "$BUILD/mrm-bridge" --config "$cfg" --situation delighting --replay "$log" \
  --port 0 --stats "$tmp/bridge.json" --mcap "$tmp/bridge.mcap" >"$tmp/bridge.txt" 2>"$tmp/bridge.err" &
bridge=$!
pids+=($bridge)
ready "$tmp/bridge.txt" "serving"
port=$(sed -n 's/.*ws:\/\/[0-9.]*:\([0-9]*\).*/\1/p' "$tmp/bridge.txt")
node "$npm/bridge_client.js" "ws://127.0.0.1:$port" "$tmp/client.json" >"$tmp/client.txt" 2>&1 &
client=$!
pids+=($client)
ready "$tmp/client.txt" "subscribed"
node "$npm/bad_clients.js" "ws://127.0.0.1:$port" >"$tmp/bad_clients.txt" 2>&1
bad=$?
cat "$tmp/bad_clients.txt"
kill -USR1 "$client"; wait "$client"
kill -TERM "$bridge"; wait "$bridge"
pids=()
cat "$tmp/bridge.txt" "$tmp/client.txt"
[[ $bad == 0 ]] || die "a bad client was not refused"
node "$npm/check_bridge.js" "$tmp/client.json" "$log" "$tmp/decode.out" || die "the client's messages"
node "$npm/check_mcap.js" "$tmp/bridge.mcap" "$log" "$tmp/decode.out" --shadow-in-step ||
  die "the bridge's recording"
jq -e '.drops == 0 and .refused_clients >= 1 and .client_errors >= 20 and .closed_clients == 1 and
       .refused == {"unknown id": 1, "wrong length": 1}' \
  "$tmp/bridge.json" >/dev/null || die "the bridge's counters: $(cat "$tmp/bridge.json")"
[[ -n ${MRM_BRIDGE_KEEP:-} ]] && cp "$tmp"/bridge.* "$MRM_BRIDGE_KEEP"/
echo PASS
