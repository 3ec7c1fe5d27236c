#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL: a short tools/soak (the long one is its own command, docs/soak.md):
# the 6-joint FD chain on vcan with a real-time master for 80 s, joint 1 and
# then mrm-sim restarted (each restart restarts the master too), 0 anomalies,
# and the report holds every figure it promises.
# Usage: soak_short.sh BUILD SRC
BUILD=$1 SRC=$2
source "$(dirname "$0")/hil_common.sh"
"$SRC/tools/soak" --build "$BUILD" --duration 80 --restart-every 20 --restart-order joint1,sim \
  --warmup 10 --out "$HIL_TMP/soak" >"$HIL_TMP/soak.txt" 2>&1
rc=$?
cat "$HIL_TMP/soak.txt"
((rc == 0)) || die "tools/soak exit $rc"
r=$HIL_TMP/soak/report.json
[[ $(jq -r '.restarts | join(",")' "$r") == joint1,sim ]] || die "the restarts were not joint1,sim"
# Two restarts: joint 1, mrm-sim and three masters lived twice or more.
[[ $(jq '[.lives[] | select(.role == "master")] | length' "$r") -eq 3 ]] || die "not 3 master lives"
[[ $(jq '[.lives[] | select(.role == "joint1" or .role == "sim")] | length' "$r") -eq 4 ]] ||
  die "joint1 and sim did not live twice each"
[[ $(jq '.sync_jitter_us.n' "$r") -gt 100 ]] || die "fewer than 100 SYNC gaps measured"
[[ $(jq -r '.cyclictest_us.p99' "$r") =~ ^[0-9]+$ ]] || die "no cyclictest p99"
[[ $(jq '.memory | length' "$r") -ge 8 ]] || die "memory of fewer than 8 lives"
note PASS
