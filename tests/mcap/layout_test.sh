#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# layout_test.sh MRM_TRACE SOURCE_DIR
# The committed Foxglove layout is what tools/foxglove/make_layout.py writes,
# and every path in it is a channel and field of an exported 6-joint MCAP file
# (with the shadow channels of --situation, and EMCY frames: the SYNC timeout).
set -uo pipefail
trace=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$src/tools/foxglove/make_layout.py" --joints 6 --out "$tmp/layout.json" || exit 1
if ! cmp -s "$tmp/layout.json" "$src/tools/foxglove/arm-layout.json"; then
  echo "FAIL: tools/foxglove/arm-layout.json differs from make_layout.py's output (run it)"; exit 1
fi
"$trace" synth --config "$src/config/chain_6joint.yaml" --situation delighting --duration 0.2 --end sync-timeout \
  --out "$tmp/chain6.log" >/dev/null || exit 1
"$trace" export --mcap "$tmp/chain6.mcap" "$tmp/chain6.log" --config "$src/config/chain_6joint.yaml" \
  --situation delighting || exit 1
node "$src/tests/npm/check_layout.js" "$src/tools/foxglove/arm-layout.json" "$tmp/chain6.mcap"
