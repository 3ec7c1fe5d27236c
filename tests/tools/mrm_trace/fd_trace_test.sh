#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# fd_trace_test.sh MRM_TRACE SRC: the trace tools on a CAN FD bench. A trace
# synthesized for config/chain_6joint.yaml (bus.format fd) holds only FD
# frames with BRS (candump "##1"); the firmware re-run over it (resim, every
# joint) reproduces every COMMAND; decode reads every frame; and one altered
# COMMAND byte makes resim fail.
set -uo pipefail
trace=$1 src=$2
cfg=$src/config/chain_6joint.yaml
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$trace" synth --config "$cfg" --situation delighting --controller adrc --duration 0.3 \
  --out "$tmp/fd.log" || { echo "FAIL: synth"; exit 1; }
frames=$(grep -c ' [0-9A-F]*#' "$tmp/fd.log")
fd=$(grep -c ' [0-9A-F]*##1' "$tmp/fd.log")
echo "$frames frames, $fd CAN FD with BRS"
[[ $frames -gt 3000 && $fd -eq $frames ]] || { echo "FAIL: not every frame is CAN FD with BRS"; exit 1; }
for j in 1 2 3 4 5 6; do
  "$trace" resim "$tmp/fd.log" --config "$cfg" --situation delighting --controller adrc --joint $j \
    >"$tmp/resim$j.txt" 2>&1 || { cat "$tmp/resim$j.txt"; echo "FAIL: resim joint $j"; exit 1; }
done
"$trace" decode "$tmp/fd.log" --dbc "$src/config/mrm_fd.dbc" >"$tmp/decoded.txt" 2>&1 || { tail "$tmp/decoded.txt"; echo "FAIL: decode"; exit 1; }
grep -qi 'wrong_format\|undecodable' "$tmp/decoded.txt" && { echo "FAIL: decode refused FD frames"; exit 1; }
awk '!done && $3 ~ /^201##1/ && ++n == 200 { sub(/##1../, "##100"); done = 1 } { print }' \
  "$tmp/fd.log" >"$tmp/altered.log"
cmp -s "$tmp/fd.log" "$tmp/altered.log" && { echo "FAIL: the alteration did not hit"; exit 1; }
"$trace" resim "$tmp/altered.log" --config "$cfg" --situation delighting --controller adrc \
  --joint 1 >"$tmp/alt.txt" 2>&1
rc=$?
[[ $rc -eq 1 ]] || { cat "$tmp/alt.txt"; echo "FAIL: resim of an altered FD trace exited $rc"; exit 1; }
echo PASS
