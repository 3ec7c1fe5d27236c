#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_criteria.sh MRM_LAB MAKE_SUMMARY
# mrm-lab check on hand-made summaries: all PASS exits 0; each broken
# criterion FAILs with its line and exits 1; a faulted baseline gives VOID
# (reported, exit 0: ADRC's own criteria still apply); a listed known failure
# is KNOWN (exit 0), a listed one that passes fails (exit 1); what cannot be
# checked exits 2 with a message naming it.
set -uo pipefail
lab=$1 make=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() {  # expect CASE RC PATTERN [check args...]
  local c=$1 want=$2 pat=$3; shift 3
  python3 "$make" "$tmp/$c.json" "$c" || { echo "FAIL $c: make_summary"; fail=1; return; }
  out=$("$lab" check "$tmp/$c.json" "$@" 2>&1)
  rc=$?
  if [[ $rc -ne $want ]] || ! grep -qE -- "$pat" <<<"$out"; then
    echo "FAIL $c: exit $rc (want $want), pattern '$pat' in:"; echo "$out"; fail=1
  else
    echo "ok   $c"
  fi
}
expect ok 0 "check: 10 PASS, 0 FAIL, 0 VOID"
expect osc 1 "FAIL arm +sadness +1 \(a\) adrc osc_rms clear of events"
expect osc 0 "0 FAIL" --osc-bound 6e-3
expect ratio 1 "FAIL arm +sadness +1 \(b1\) sgn/adrc quiet"
expect max_e 1 "FAIL arm +sadness +1 \(c\) adrc max\|e\|"
expect reference 1 "FAIL arm +sadness +1 \(d\) adrc quiet max\|ev\|.*2x ref's"
expect void 0 "VOID arm +sadness +1 \(b1\).*baseline-sgn faulted"
printf 'arm sadness 1 (b1)  # a reason\narm sadness 1 (d)  # the same cause\n' > "$tmp/known.txt"
expect ratio 0 "KNOWN arm +sadness +1 \(b1\).*known: a reason" --known-failures "$tmp/known.txt"
expect ok 1 "FAIL arm +sadness +1 \(b1\).*listed as a known failure but passes" \
  --known-failures "$tmp/known.txt"
printf 'arm sadness 1 (b1)\n' > "$tmp/noreason.txt"
expect ratio 2 "noreason.txt:1: a known failure needs its reason" --known-failures "$tmp/noreason.txt"
expect no_sgn 2 "arm/sadness: the criteria compare adrc with baseline-sgn"
expect ok 2 "--reference nowhere.yaml: not a bench of the sweep" --reference nowhere.yaml
echo '{"benches": 3}' > "$tmp/bad.json"
out=$("$lab" check "$tmp/bad.json" 2>&1); rc=$?
[[ $rc -eq 2 ]] && grep -q "bad.json: malformed summary" <<<"$out" && echo "ok   malformed" \
  || { echo "FAIL malformed: exit $rc: $out"; fail=1; }
exit $fail
