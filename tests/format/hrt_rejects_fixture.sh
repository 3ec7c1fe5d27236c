#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The hrt_ checker still fails on a violation: run on a fixture holding one,
# it must exit 1 (not 0, not a usage error), name the bad callee and only it
# (the fixture's allowed calls let through).
#   hrt_rejects_fixture.sh PYTHON CHECKER SOURCE_DIR FIXTURE CALLEE
set -uo pipefail
[ $# -eq 5 ] || { echo "usage: $0 PYTHON CHECKER SOURCE_DIR FIXTURE CALLEE" >&2; exit 2; }
out=$("$1" "$2" "$3" "$4" 2>&1)
rc=$?
printf '%s\n' "$out"
[ "$rc" -eq 1 ] || { echo "FAIL: the checker exited $rc on $4, expected 1"; exit 1; }
grep -q "calls $5()" <<<"$out" || { echo "FAIL: the checker did not name $5()"; exit 1; }
grep -q " 1 problem(s)" <<<"$out" || { echo "FAIL: more than the one bad call named"; exit 1; }
echo "ok: the checker rejects $4"
