#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# busload_test.sh MRM_TRACE DATA_DIR: the numbers of PROTOCOL.md and can-facts.md.
set -uo pipefail
trace=$1 data=$2
out=$("$trace" busload --rate 1000 --limit 0.7) || { echo "FAIL: exit $?"; exit 1; }
echo "$out"
fail=0
grep -qE '^ +2 +575\.0 ' <<<"$out" || { echo "FAIL: 2 joints != 575 us per cycle"; fail=1; }
grep -qE '^ +3 +815\.0 ' <<<"$out" || { echo "FAIL: 3 joints != 815 us per cycle"; fail=1; }
grep -q 'at most 2 joint(s) at 1000 Hz within 70% load' <<<"$out" || { echo "FAIL: classic capacity"; fail=1; }
grep -q 'at most 6 joint(s) at 1000 Hz within 70% load' <<<"$out" || { echo "FAIL: FD capacity"; fail=1; }
"$trace" busload "$data/delighting_adrc.log" || { echo "FAIL: trace busload"; fail=1; }

# --config: the shipped 6-joint chain fits one FD bus; the same chain declared
# classic does not, and says so (exit 1, a warning naming the bench and the bus).
src=$(cd "$data/../.." && pwd)
out=$("$trace" busload --config "$src/config/chain_6joint.yaml") || { echo "FAIL: chain_6joint (fd) exit $?"; fail=1; }
echo "$out"
grep -q 'fits (fd)' <<<"$out" || { echo "FAIL: chain_6joint does not fit its FD bus"; fail=1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp "$src/config/conditions.yaml" "$src/config/situations.yaml" "$tmp/"
sed 's/^  format: fd /  format: classic /' "$src/config/chain_6joint.yaml" >"$tmp/classic.yaml"
out=$("$trace" busload --config "$tmp/classic.yaml" 2>&1); rc=$?
echo "$out"
[[ $rc -eq 1 ]] || { echo "FAIL: a classic 6-joint bus exits $rc, not 1"; fail=1; }
grep -q "WARNING: $tmp/classic.yaml: bus (one bus): 6 joints load it 154.7% as classic frames" <<<"$out" ||
  { echo "FAIL: no warning for the classic 6-joint bus"; fail=1; }
sed 's/^  format: fd /  format: ethernet /' "$src/config/chain_6joint.yaml" >"$tmp/bad.yaml"
out=$("$trace" busload --config "$tmp/bad.yaml" 2>&1); rc=$?
[[ $rc -eq 2 ]] && grep -q "bad.yaml: bus.format: 'ethernet' is not one of classic, fd" <<<"$out" ||
  { echo "FAIL: a bad bus.format: exit $rc: $out"; fail=1; }
exit $fail
