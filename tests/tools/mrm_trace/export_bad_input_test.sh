#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# export_bad_input_test.sh MRM_TRACE SOURCE_DIR
# mrm-trace export on bad input: a file that is no candump log, a truncated
# trace, an empty one, a missing one, an unwritable output: exit 2 naming the
# file (and line), and neither OUT nor OUT.tmp left behind. Unknown ids and
# wrong lengths are refused and counted, the file still written (exit 0).
set -uo pipefail
trace=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
source "$(dirname "$0")/expect.sh"
nothing_left() {
  if [[ -e $tmp/out.mcap || -e $tmp/out.mcap.tmp ]]; then
    echo "FAIL $1: an output file was left behind"; fail=1
  fi
}
good=$src/tests/data/delighting_adrc.log
cp "$src/config/chain_6joint.yaml" "$tmp/arm.yaml" 2>/dev/null
expect not_candump 2 'arm.yaml:[0-9]+: expected .*nothing written' -- "$trace" export --mcap "$tmp/out.mcap" "$tmp/arm.yaml"
nothing_left not_candump
{ head -n 300 "$good"; printf '(1700000000.05'; } > "$tmp/trunc.log"
expect truncated 2 'trunc.log:301: .*nothing written' -- "$trace" export --mcap "$tmp/out.mcap" "$tmp/trunc.log"
nothing_left truncated
: > "$tmp/empty.log"
expect empty 2 'empty.log: no CAN frames' -- "$trace" export --mcap "$tmp/out.mcap" "$tmp/empty.log"
nothing_left empty
expect missing 2 'nope.log' -- "$trace" export --mcap "$tmp/out.mcap" "$tmp/nope.log"
expect unwritable 2 'export: [^ ]*no/such/dir/out.mcap.tmp: No such file' -- "$trace" export --mcap "$tmp/no/such/dir/out.mcap" "$good"
{ head -n 50 "$good"; echo "(1700000000.500000) vcan0 123#DEADBEEF"
  echo "(1700000000.500010) vcan0 7FF#00"; echo "(1700000000.500020) vcan0 182#00"; } > "$tmp/odd.log"
expect refused 0 '53 frames, 50 decoded.*refused \(unknown id\): 2; refused \(wrong length\): 1' -- \
  "$trace" export --mcap "$tmp/out.mcap" "$tmp/odd.log"
[[ -s $tmp/out.mcap && ! -e $tmp/out.mcap.tmp ]] || { echo "FAIL refused: no file written"; fail=1; }
exit $fail
