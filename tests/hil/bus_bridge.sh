#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL, the live Foxglove bridge: the 6-joint CAN FD chain
# (config/chain_6joint.yaml) at 1 kHz on vcan0 (mrm-lab run --bus: mrm-sim,
# mrm-master, six mrm-joint), mrm-bridge serving it, @foxglove/ws-protocol's
# client subscribed to every channel (tests/npm/bridge_client.js) and clients
# that send garbage or subscribe to nothing (bad_clients.js) at the same time.
# Every message is delivered (the bridge's drop counter printed and 0), valid
# against its advertised schema and equal to `mrm-trace decode` of candump's
# log of the same bus, the shadow firmware's channels (tracking error, ESO) in
# step with the joints; the bad clients are refused and counted; the status
# channel says the bus went quiet; the bridge's own MCAP recording (--mcap)
# passes @mcap/core and equals the bus too. Prints the bridge's CPU as a ratio to the
# bench processes' in the same run.
# Usage: bus_bridge.sh BUILD SRC DURATION_S
BUILD=$1 SRC=$2 DUR=$3
source "$(dirname "$0")/hil_common.sh"
[[ -d $SRC/tests/npm/node_modules/@foxglove/ws-protocol ]] ||
  die "tests/npm/node_modules lacks @foxglove/ws-protocol: run tools/setup-deps.sh"

make_shifted_config "$HIL_TMP/cfg" "$SRC/config/chain_6joint.yaml"
cfg=$HIL_TMP/cfg/bench.yaml
start=$SECONDS
"$SRC/tools/with-vcan" --timeout $((DUR * 240 + 180)) -- \
  bash "$(dirname "$0")/bridge_inner.sh" "$BUILD" "$SRC" "$cfg" "$DUR" "$HIL_TMP" ||
  { cat "$HIL_TMP"/run.txt "$HIL_TMP"/bridge.* "$HIL_TMP"/client.txt 2>/dev/null; die "bus run failed"; }
note "6 joints on CAN FD with the bridge: ${DUR} s simulated in $((SECONDS - start)) s wall"
note "$(tail -n 1 "$HIL_TMP/bridge.txt")"
note "$(cat "$HIL_TMP/client.txt")"
cat "$HIL_TMP/bad_clients.txt"
grep -q '^bad_clients exit 0$' "$HIL_TMP/bad_clients.txt" || die "a bad client was not refused"
grep -q 'drops 0 (queue 0, kernel 0, clients 0)' "$HIL_TMP/bridge.txt" || die "the bridge dropped messages"

logs=("$HIL_TMP"/candump-*.log)
[[ -f ${logs[0]} ]] || die "candump -l wrote no log"
grep -q DROPCOUNT "${logs[0]}" && die "candump dropped frames; the counts cannot be checked"
"$BUILD/mrm-trace" decode "${logs[0]}" >"$HIL_TMP/decode.txt" ||
  die "mrm-trace decode found bad frames: $(tail -n 3 "$HIL_TMP/decode.txt")"
node "$SRC/tests/npm/check_bridge.js" "$HIL_TMP/client.json" "${logs[0]}" "$HIL_TMP/decode.txt" ||
  die "the client's messages differ from the bus's"

# What the bridge recorded (--mcap): read by @mcap/core, the same frames and
# values as candump's log (at the bridge's socket's receive times).
node "$SRC/tests/npm/check_mcap.js" "$HIL_TMP/bridge.mcap" "${logs[0]}" "$HIL_TMP/decode.txt" \
  --shadow-in-step --time-tolerance-ns 1000000 || die "the bridge's recording differs from the bus"

# The bad clients were counted; the status said the bus went quiet, every joint silent.
jq -e '.refused_clients >= 1 and .client_errors >= 20 and .closed_clients == 1 and .bus_quiet and
       ([.joints[] | select(.silent | not)] | length == 0)' "$HIL_TMP/bridge.json" >/dev/null ||
  die "the bridge's final status is not as expected: $(cat "$HIL_TMP/bridge.json")"

# The bridge's cost: its CPU time over the bench processes' (mrm-lab and its
# children) in the same run; the second line of bash's `times` is the children's.
read -r cu cs < <(sed -n 2p "$HIL_TMP/times.txt" |
  awk '{ for (i = 1; i <= 2; ++i) { split($i, a, "m"); sub("s", "", a[2]); v[i] = a[1] * 60 + a[2] } print v[1], v[2] }')
bc_cpu=$(jq .cpu_s "$HIL_TMP/bridge.json")
awk -v b="$bc_cpu" -v u="$cu" -v s="$cs" 'BEGIN { printf "bridge CPU %.2f s, the bench processes %.2f s: ratio %.3f\n", b, u + s, b / (u + s) }'
note PASS
