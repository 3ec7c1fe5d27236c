#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The test command of the README: installs what is missing, builds with
# warnings as errors, and runs every test, the hardware-in-the-loop ones on a
# real vcan0 (natively, or inside user-mode Linux: tools/with-vcan).
#   tools/run-tests.sh [ctest args...]     e.g. -R control
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-deps.sh
# A skipped test is not a passed one: each ctest run writes a JUnit report
# (the whole output of every test, for gtest's SKIPPED lines) and
# tests/support/check_no_skips.py fails the command on a skip that is not on
# tests/allowed_skips.txt, and, on the full run, on a registered test that no
# run selected.
reports=$(mktemp -d)
trap 'rm -rf "$reports"' EXIT
runs=0
ctest() {
  runs=$((runs + 1))
  command ctest "$@" --test-output-size-passed 10000000 --test-output-size-failed 10000000 \
    --output-junit "$reports/$runs.xml"
  python3 tests/support/check_no_skips.py --allowed tests/allowed_skips.txt "$reports/$runs.xml"
}
ci_reports=()
cmake --preset ci >/dev/null
cmake --build --preset ci
# Everything that needs no CAN bus: deterministic, run once.
ctest --preset ci -j2 -LE 'hil|family' "$@"
ci_reports+=("$reports/$runs.xml")
# Sanitizers (docs/sanitizers.md): the unit tests above again under
# AddressSanitizer + UBSan, each libFuzzer target for a bounded time (label
# fuzz, tests/fuzz), and the threaded parts under ThreadSanitizer. Each preset
# builds only the targets its tests need.
cmake --preset asan >/dev/null
cmake --build --preset asan
ctest --preset asan "$@"
ctest --preset fuzz "$@"
cmake --preset tsan >/dev/null
cmake --build --preset tsan
ctest --preset tsan "$@"
# The module family: every arm of config/family, 3 situations x 3
# controllers x 120 s, checked against the acceptance criteria and the listed
# known failures (a few minutes on 2 cores); its open members (label open,
# config/family/open_members.txt) run apart: ctest --preset ci -L open.
ctest --preset ci -L family -LE open "$@"
ci_reports+=("$reports/$runs.xml")
# The HIL tests on vcan, once: a test that fails sometimes is a bug to find,
# not something to retry (the loaded-host campaigns behind this are in
# CHANGELOG.md). Label `open`: a test that asserts a claim an open issue
# has not met yet; it stays red until the claim is met, and runs apart: ctest
# --preset ci -L open (today the friction-drift bound, Situations/FrictionDriftOpen;
# faults.vcan.sim_stop_realtime runs here since the real-time supervision counts
# periods, not runs; CHANGELOG.md).
ctest --preset ci -j2 -L hil -LE open "$@"
ci_reports+=("$reports/$runs.xml")
# The three ci runs together ran every registered test but the `open` ones.
if (($# == 0)); then
  command ctest --preset ci -N -LE open | sed -n 's/^ *Test *#[0-9]*: //p' >"$reports/registered"
  python3 tests/support/check_no_skips.py --allowed tests/allowed_skips.txt \
    --registered "$reports/registered" "${ci_reports[@]}"
fi
