#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The committed config/mrm.dbc, config/mrm_fd.dbc and PROTOCOL.md's wire tables are what the one
# wire table (firmware/protocol/wire_table.h, wire_values.h) generates; and the
# check really fails, naming file and line, when either is edited by hand.
#   wire_generated_test.sh MRM_WIRE_GEN SOURCE_DIR
set -uo pipefail
gen=$1 src=$2
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

out=$("$gen" --check "$src" 2>&1); rc=$?
echo "$out"
check "the committed DBC and PROTOCOL.md match the table" '[ $rc -eq 0 ]'

tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/config" "$tmp/firmware/protocol"
cp "$src/config/mrm.dbc" "$src/config/mrm_fd.dbc" "$tmp/config/"; cp "$src/firmware/protocol/PROTOCOL.md" "$tmp/firmware/protocol/"
sed -i 's/ SG_ Cycle : 40|8@1+/ SG_ Cycle : 41|8@1+/' "$tmp/config/mrm.dbc"
out=$("$gen" --check "$tmp" 2>&1); rc=$?
echo "$out"
check "a hand-edited DBC signal fails the check (exit 1)" '[ $rc -eq 1 ]'
line=$(grep -n ' SG_ Cycle : 41|8' "$tmp/config/mrm.dbc" | head -1 | cut -d: -f1)
check "the message names the DBC and its line $line" 'grep -q "mrm.dbc:$line differs" <<<"$out"'

cp "$src/config/mrm.dbc" "$tmp/config/"
sed -i 's/^BA_ "VFrameFormat" BO_ 385 14;/BA_ "VFrameFormat" BO_ 385 0;/' "$tmp/config/mrm_fd.dbc"
out=$("$gen" --check "$tmp" 2>&1); rc=$?
check "a SENSOR_J1 marked classic in the FD DBC fails the check" '[ $rc -eq 1 ] && grep -q "mrm_fd.dbc:[0-9]* differs" <<<"$out"'
cp "$src/config/mrm_fd.dbc" "$tmp/config/"
sed -i 's/| 1 ms | CRC + alive |/| 2 ms | CRC + alive |/' "$tmp/firmware/protocol/PROTOCOL.md"
out=$("$gen" --check "$tmp" 2>&1); rc=$?
check "a hand-edited PROTOCOL.md table fails the check" '[ $rc -eq 1 ] && grep -q "PROTOCOL.md:[0-9]* differs" <<<"$out"'

cp "$src/firmware/protocol/PROTOCOL.md" "$tmp/firmware/protocol/"
sed -i 's/<!-- wire-table: SENSOR -->/<!-- wire-table: SENSORS -->/' "$tmp/firmware/protocol/PROTOCOL.md"
out=$("$gen" --check "$tmp" 2>&1); rc=$?
echo "$out"
check "an unknown block name is refused (exit 2) naming it and its line" \
  '[ $rc -eq 2 ] && grep -q "line [0-9]*: no table is called .SENSORS." <<<"$out"'

# --write repairs a hand-edited DBC.
cp "$src/firmware/protocol/PROTOCOL.md" "$tmp/firmware/protocol/"
sed -i 's/ SG_ Cycle : 40|8@1+/ SG_ Cycle : 41|8@1+/' "$tmp/config/mrm.dbc"
"$gen" --write "$tmp" >/dev/null
check "--write restores what the table generates" '"$gen" --check "$tmp" >/dev/null 2>&1'
exit $fail
