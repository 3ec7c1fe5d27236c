#!/usr/bin/env bash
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
exit $fail
