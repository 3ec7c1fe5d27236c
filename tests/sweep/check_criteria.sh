#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_criteria.sh MRM_LAB MAKE_SUMMARY SOURCE_DIR
# mrm-lab check on hand-made summaries: all PASS exits 0; each broken
# criterion FAILs with its line and exits 1; where baseline-sgn faulted the
# comparison is made against baseline-sat, where both did over the window
# before the fault (the sweep's reruns), and with no baseline to compare a
# VOID fails (exit 1); the totals print the VOID and KNOWN counts. A listed
# known failure is KNOWN under its ceiling (exit 0) and FAILs above it, when
# listed against another baseline, or when it passes (exit 1); a line that
# would excuse ADRC is refused at load (exit 2), before a sweep runs. A
# baseline's run line (every baseline faulted before the comparison's window)
# makes the VOIDs without a comparison KNOWN; stale once a baseline runs past
# its ceiling or is compared. Members left out of a sweep print as LEFT OUT;
# sweep --exclude-file/--only-file refuse a name that is no member. What
# cannot be checked exits 2 with a message naming it.
set -uo pipefail
lab=$1 make=$2 src=$3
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
counts() {  # counts PASS FAIL KNOWN VOID COMPARED UNCOMPARED [RUN_KNOWN]: the totals line
  local rk=${7:-0}
  echo "check: $1 PASS, $2 FAIL, $3 KNOWN, $4 VOID \(baseline-sgn faulted: $5 compared with another baseline, $6 without a comparison: $rk KNOWN by a baseline's run line, $(($6 - rk)) FAIL\)"
}
expect ok 0 "$(counts 10 0 0 0 0 0)"
expect osc 1 "FAIL arm +sadness +1 \(a\) adrc osc_rms clear of events"
expect osc 0 "0 FAIL" --osc-bound 6e-3
expect ratio 1 "FAIL arm +sadness +1 \(b1\) sgn/adrc quiet"
expect tv 1 "FAIL arm +sadness +1 \(b2\) sgn/adrc torque TV"
expect max_e 1 "FAIL arm +sadness +1 \(c\) adrc max\|e\|"
expect reference 1 "FAIL arm +sadness +1 \(d\) adrc quiet max\|ev\|.*2x ref's"
# baseline-sgn faulted: against baseline-sat when it did not fault, else VOID, a failure.
expect void 1 "VOID arm +sadness +1 \(b1\).*nothing compared"
expect void 1 "$(counts 7 3 0 3 0 3)"
expect void_sat_fault 1 "VOID arm +sadness +1 \(c\).*nothing compared"
expect void_sat 0 "PASS arm +sadness +1 \(b1\) sat/adrc quiet.*compared with baseline-sat"
expect void_sat 0 "$(counts 10 0 0 3 3 0)"
expect void_sat_tv 1 "FAIL arm +sadness +1 \(b2\) sat/adrc torque TV"
# Both faulted: compared over the window before the fault, where the sweep reran them.
expect void_before 0 "PASS arm +sadness +1 \(c\).*compared with baseline-sgn before its fault, both over 0-29.990 s"
expect void_before 0 "$(counts 10 0 0 3 3 0)"
expect void_before_tv 1 "FAIL arm +sadness +1 \(b2\) sgn/adrc torque TV +2.000e\+00"
# Known failures: a baseline's (b2), with its figure (the excess) and a ceiling.
k=$tmp/known.txt
printf 'arm sadness 1 (b2) baseline-sgn 1.5<=1.6  # a reason\n' > "$k"
expect tv 0 "KNOWN arm +sadness +1 \(b2\).*known \(1.5<=1.6, listed at 1.5\):.*a reason" \
  --known-failures "$k"
expect tv 0 "$(counts 9 0 1 0 0 0)" --known-failures "$k"
expect ok 1 "FAIL arm +sadness +1 \(b2\).*listed as a known failure but passes" --known-failures "$k"
expect tv_reference 1 "FAIL arm +sadness +1 \(b2\).*ADRC fails its own criteria here" \
  --known-failures "$k"
expect void_sat_tv 1 "FAIL arm +sadness +1 \(b2\).*against baseline-sgn, compared with baseline-sat" \
  --known-failures "$k"
printf 'arm sadness 1 (b2) baseline-sat 1.5<=1.6  # a reason\n' > "$k"
expect void_sat_tv 0 "$(counts 9 0 1 3 3 0)" --known-failures "$k"
printf 'arm sadness 1 (b2) baseline-sgn 1.2<=1.3  # grew\n' > "$k"
expect tv 1 "FAIL arm +sadness +1 \(b2\).*beyond its ceiling: excess 1.5 > 1.3" --known-failures "$k"
printf 'other sadness 1 (b2) baseline-sgn 1.2<=1.3  # gone\n' > "$k"
expect ok 1 "FAIL other +sadness +1 \(b2\) known failure not in the sweep" --known-failures "$k"
# A member the sweep left out: LEFT OUT, its known lines neither honoured nor stale.
printf 'gone sadness 1 (b2) baseline-sgn 1.2<=1.3  # gone\n' > "$k"
expect left_out 0 "LEFT OUT of this check: gone: open: a claim not met" --known-failures "$k"
expect left_out 0 "check: 1 member\(s\) LEFT OUT, not checked here: gone" --known-failures "$k"
# A baseline's run line: every baseline faulted too early to compare; the VOIDs
# without a comparison are KNOWN (never PASS) with it, FAIL without it.
printf 'arm sadness 0 run baseline-sgn 0.2<=10  # both fault at once\n' > "$k"
expect void 0 "KNOWN arm +sadness +1 \(b1\).*nothing compared.*known \(every baseline faulted, baseline-sgn after 0.200 s<=10, listed at 0.2\): both fault at once" \
  --known-failures "$k"
expect void 0 "$(counts 7 0 3 3 0 3 3)" --known-failures "$k"
expect void 1 "$(counts 7 3 0 3 0 3 0)"
expect ok 1 "FAIL arm +sadness +0 run +baseline run known failure.*a baseline did not fault or ran long enough to be compared: remove" \
  --known-failures "$k"
expect void_before 1 "FAIL arm +sadness +0 run +baseline run known failure.*ran long enough to be compared: remove .*known.txt:1" \
  --known-failures "$k"
printf 'arm sadness 0 run baseline-sat 0.3<=10  # sat ran longest\n' > "$k"
expect void_sat_fault 0 "$(counts 7 0 3 3 0 3 3)" --known-failures "$k"
printf 'arm sadness 0 run baseline-sgn 0.2<=10  # not the longest\n' > "$k"
expect void_sat_fault 1 "FAIL arm +sadness +0 run .*names baseline-sgn, but baseline-sat ran longest" \
  --known-failures "$k"
printf 'arm sadness 0 run baseline-sat 9.5<=10  # grew\n' > "$k"
expect void_long 1 "FAIL arm +sadness +0 run .*ran 10.500 s before its fault, beyond the ceiling 10 s" \
  --known-failures "$k"
expect void_long 1 "VOID arm +sadness +1 \(b1\)" --known-failures "$k"
# Refused at load (exit 2): a line that would excuse ADRC, or is malformed.
refused() {  # refused LINE PATTERN
  printf '# a comment\n\n%s\n' "$1" > "$k"
  expect ratio 2 "known.txt:3: $2" --known-failures "$k"
}
refused 'arm sadness 0 run adrc 2<=3  # x' "a run that faults .* is ADRC's"
refused 'arm sadness 1 run baseline-sgn 2<=3  # x' "a run line is the run's, joint 0"
refused 'arm sadness 0 run baseline-sgn 11<=10  # x' "figure<=ceiling: on a run line"
refused 'arm sadness 0 run baseline-sgn 1<=10' "a known failure needs its reason"
refused 'arm sadness 1 (a) baseline-sgn 2<=3  # x' "\(a\) is ADRC's own oscillation"
refused 'arm sadness 1 (b1) baseline-sgn 2<=3  # x' "\(b1\) fails only when"
refused 'arm sadness 1 (c) baseline-sgn 2<=3  # x' "\(c\) fails only when the baseline tracks better"
refused 'arm sadness 1 (d) baseline-sgn 2<=3  # x' "\(d\) is ADRC's own"
refused 'arm sadness 1 (b2) adrc 2<=3  # x' "names adrc: a known failure is only ever a baseline's"
refused 'arm sadness 1 (b2) pid 2<=3  # x' "'pid' is not a controller"
refused 'arm sadness 1 (e) baseline-sgn 2<=3  # x' "'\(e\)' is not a criterion"
refused 'arm sadness 1 (b2) baseline-sgn 2<=1.5  # x' "figure<=ceiling"
refused 'arm sadness 1 (b2) baseline-sgn 0.9<=1.5  # x' "figure<=ceiling"
refused 'arm sadness 1 (b2)  # the old format' "expected 'bench situation joint criterion baseline"
refused 'arm sadness 1 (b2) baseline-sgn 2<=3' "a known failure needs its reason"
printf 'arm sadness 1 (b2) baseline-sgn 2<=3  # x\narm sadness 1 (b2) baseline-sgn 2<=3  # y\n' > "$k"
expect ratio 2 "known.txt:2: listed twice \(first on line 1\)" --known-failures "$k"
# sweep --check refuses it before any run.
printf 'j2_mode_b sadness 1 (d) baseline-sgn 2<=3  # x\n' > "$k"
out=$("$lab" sweep --configs "$src/config/family/j2_mode_b.yaml" --duration 0.05 --check --quiet \
  --known-failures "$k" --out "$tmp/sweep" 2>&1); rc=$?
[[ $rc -eq 2 ]] && grep -q "known.txt:1: (d) is ADRC's own" <<<"$out" && [[ ! -e $tmp/sweep ]] \
  && echo "ok   sweep refuses first" || { echo "FAIL sweep refuses first: exit $rc: $out"; fail=1; }
# sweep --exclude-file / --only-file: a name that is no member of the family, before any run.
for flag in --exclude-file --only-file; do
  printf 'j2_nowhere  # x\n' > "$k"
  out=$("$lab" sweep --family "$src/config/family" $flag "$k" --duration 0.05 --quiet \
    --out "$tmp/sweep" 2>&1); rc=$?
  [[ $rc -eq 2 ]] && grep -q -- "$flag .*known.txt:1: 'j2_nowhere' is not a member of the family" <<<"$out" \
    && [[ ! -e $tmp/sweep ]] && echo "ok   $flag refuses a non-member" \
    || { echo "FAIL $flag refuses a non-member: exit $rc: $out"; fail=1; }
done
printf 'j2_mode_b\n' > "$k"
out=$("$lab" sweep --family "$src/config/family" --only-file "$k" --quiet --out "$tmp/sweep" 2>&1)
rc=$?
[[ $rc -eq 2 ]] && grep -q "known.txt:1: j2_mode_b: a listed member needs its reason" <<<"$out" \
  && echo "ok   member needs a reason" || { echo "FAIL member needs a reason: exit $rc: $out"; fail=1; }
# An --only-file that lists no member (no open claim left): nothing run, exit 0.
printf '# no member\n' > "$k"
out=$("$lab" sweep --family "$src/config/family" --only-file "$k" --check --quiet \
  --out "$tmp/sweep" 2>&1); rc=$?
[[ $rc -eq 0 ]] && grep -q "known.txt lists no member: nothing to check" <<<"$out" \
  && [[ ! -e $tmp/sweep ]] && echo "ok   empty --only-file" \
  || { echo "FAIL empty --only-file: exit $rc: $out"; fail=1; }
expect no_sgn 2 "arm/sadness: the criteria compare adrc with baseline-sgn"
expect ok 2 "--reference nowhere.yaml: not a bench of the sweep" --reference nowhere.yaml
echo '{"benches": 3}' > "$tmp/bad.json"
out=$("$lab" check "$tmp/bad.json" 2>&1); rc=$?
[[ $rc -eq 2 ]] && grep -q "bad.json: malformed summary" <<<"$out" && echo "ok   malformed" \
  || { echo "FAIL malformed: exit $rc: $out"; fail=1; }
exit $fail
