#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The test command of the README: installs what is missing, builds with
# warnings as errors, and runs every test, the hardware-in-the-loop ones on a
# real vcan0 (natively, or inside user-mode Linux: tools/with-vcan).
#   tools/run-tests.sh [ctest args...]     e.g. -R control
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-deps.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
# Everything that needs no CAN bus: deterministic, run once.
ctest --preset ci -j2 -LE 'hil|family' "$@"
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
# known failures (a few minutes on 2 cores).
ctest --preset ci -L family "$@"
# The HIL tests on vcan, once: a test that fails sometimes is a bug to find,
# not something to retry (the loaded-host campaigns behind this are in
# CHANGELOG.md). Label `open`: a test that asserts a claim an open issue
# has not met yet; it stays red until the claim is met, and runs apart: ctest
# --preset ci -L open (none today: faults.vcan.sim_stop_realtime runs here
# since the real-time supervision counts periods, not runs; CHANGELOG.md).
ctest --preset ci -j2 -L hil -LE open "$@"
