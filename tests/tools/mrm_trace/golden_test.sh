#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# golden_test.sh MRM_TRACE DATA_DIR SITUATION
# (a) The golden trace of a situation: the firmware re-run over it must
# reproduce every recorded COMMAND frame (resim exit 0), and analyze's metrics
# must lie within the thresholds of DATA_DIR/expected.json: not worse, and not
# more than better_factor better (a slack threshold fails too).
set -uo pipefail
trace=$1 data=$2 sit=$3
log="$data/${sit}_adrc.log"
settle=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['runs'][sys.argv[2]]['settle_s'])" \
  "$data/expected.json" "${sit}_adrc" 2>/dev/null || echo 0.2)
"$trace" resim "$log" --situation "$sit" --controller adrc || { echo "FAIL: resim differs"; exit 1; }
"$trace" analyze "$log" --situation "$sit" --settle "$settle" --expect "$data/expected.json" \
  --expect-key "${sit}_adrc" || { echo "FAIL: metrics outside the thresholds"; exit 1; }
# The regression check must be able to fail: a trace whose commands were
# altered (one torque byte of joint 1, cycle 500) must make resim exit 1.
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
awk 'BEGIN{done=0} !done && $3 ~ /^201#/ && ++n == 500 { sub(/#../, "#00"); done=1 } {print}' "$log" > "$tmp"
"$trace" resim "$tmp" --situation "$sit" --controller adrc --joint 1 > "$tmp.out"
rc=$?
cat "$tmp.out"; rm -f "$tmp.out"
[[ $rc -eq 1 ]] || { echo "FAIL: resim of an altered trace exited $rc, expected 1"; exit 1; }
echo PASS
