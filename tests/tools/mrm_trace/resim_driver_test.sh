#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# resim_driver_test.sh MRM_TRACE SRC
# resim's driver model against recordings generated here from the current
# firmware (nothing depends on the law's numbers):
#  - a joint lagging hundreds of cycles behind a fast player (the failure of
#    resim's first driver model: a late answer's 8-bit cycle byte equal to a newer pending
#    cycle's; a player silence longer than sync_timeout_s while the joint still
#    works through its backlog): 0 differences, counters equal the recording;
#  - a real held cycle (the samples of cycle 500 after the sensor deadline):
#    0 differences, and resim shows it (held=1 late=1, 1 held at the deadline);
#    without the driver model it differs; a "held" answer stamped before any
#    deadline could fire is flagged;
#  - --joint-stats: the live joint's counts must equal resim's.
set -uo pipefail
trace=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
lag=$src/tests/tools/mrm_trace/make_lagging_trace.py
sit=(--situation delighting --controller adrc)
timeout_s=$(awk '$1 == "sync_timeout_s:" {print $2}' "$src/config/bench_2joint.yaml")
source "$(dirname "$0")/expect.sh"
"$trace" synth "${sit[@]}" --duration 1.2 --end sync-timeout --out "$tmp/bench.log" || exit 1
# Lag with jitter: late answers meet newer cycles' bytes.
python3 "$lag" "$tmp/bench.log" "$tmp/lag_bytes.log" --slow-ms 25 --jitter-ms 15 \
  --sync-timeout-s "$timeout_s" | tee "$tmp/gen" || exit 1
grep -qE '; [1-9][0-9]* late answers' "$tmp/gen" || { echo "FAIL: no byte collision in the lagging trace"; fail=1; }
expect lagging_bytes 0 'identical.*0 differences' -- "$trace" resim "$tmp/lag_bytes.log" "${sit[@]}" --joint 1
grep -q 'held=0 late=0 rejected=0 faults=1 (driver model: 0 held at the sensor deadline, 1 SYNC timeouts)' "$tmp/out" ||
  { echo "FAIL lagging_bytes: counters"; fail=1; }
# Lag with a player silence longer than the SYNC timeout (the joint is busy).
python3 "$lag" "$tmp/bench.log" "$tmp/lag_pause.log" --slow-ms 25 --jitter-ms 0 \
  --pause-after 1500 --pause-ms "$(python3 -c "print(1500 * $timeout_s)")" --sync-timeout-s "$timeout_s" |
  tee "$tmp/gen" || exit 1
grep -qE ', [1-9][0-9]* player silences' "$tmp/gen" || { echo "FAIL: no player silence in the lagging trace"; fail=1; }
expect lagging_pause 0 'identical.*0 differences' -- "$trace" resim "$tmp/lag_pause.log" "${sit[@]}" --joint 1
grep -q '1 SYNC timeouts' "$tmp/out" || { echo "FAIL lagging_pause: one SYNC timeout (the final one)"; fail=1; }

# A real held cycle.
"$trace" synth "${sit[@]}" --duration 1.2 --late-sensor 500 --end exit --out "$tmp/held.log" || exit 1
expect held 0 'identical.*0 differences' -- "$trace" resim "$tmp/held.log" "${sit[@]}" --joint 1
grep -q 'held=1 late=1 rejected=0 faults=0 (driver model: 1 held at the sensor deadline' "$tmp/out" &&
  grep -qE 'recording: [0-9]+ STATUS \(last: held=1 ' "$tmp/out" || { echo "FAIL held: counters"; fail=1; }
expect held_without_model 1 'DIFFERENT.*first at cycle 500' -- \
  "$trace" resim "$tmp/held.log" "${sit[@]}" --joint 1 --no-driver-model
# The held answer restamped 1 ms after its SYNC: no deadline could have fired.
awk '/ 080#F4010000$/ { t = substr($1, 2, length($1) - 2) }
     t != "" && / 201#/ && !done { sub(/^\([0-9.]+\)/, sprintf("(%.6f)", t + 0.001)); done = 1 }
     { print }' "$tmp/held.log" >"$tmp/held_early.log"
expect held_early 1 'before the sensor deadline' -- "$trace" resim "$tmp/held_early.log" "${sit[@]}" --joint 1

# The live joint's counters.
echo '{"held_cycles": 1, "late": 1, "rejected_frames": 0, "faults": 0}' >"$tmp/live_ok.json"
echo '{"held_cycles": 0, "late": 0, "rejected_frames": 0, "faults": 0}' >"$tmp/live_bad.json"
echo '{"held_cycles": 1}' >"$tmp/live_short.json"
expect stats_same 0 'live joint .*: the same' -- \
  "$trace" resim "$tmp/held.log" "${sit[@]}" --joint 1 --joint-stats "$tmp/live_ok.json"
expect stats_differ 1 'DIFFERENT from resim' -- \
  "$trace" resim "$tmp/held.log" "${sit[@]}" --joint 1 --joint-stats "$tmp/live_bad.json"
expect stats_malformed 2 'no unsigned "late"' -- \
  "$trace" resim "$tmp/held.log" "${sit[@]}" --joint 1 --joint-stats "$tmp/live_short.json"
expect stats_needs_joint 2 'needs --joint' -- \
  "$trace" resim "$tmp/held.log" "${sit[@]}" --joint-stats "$tmp/live_ok.json"
[[ $fail -eq 0 ]] && echo PASS
exit $fail
