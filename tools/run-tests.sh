#!/usr/bin/env bash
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
ctest --preset ci -j2 -LE hil "$@"
# The HIL tests on vcan. Under user-mode Linux on a loaded host a lock-step bus
# run has been seen to differ from the in-process run in one cycle, about one
# run in three (never natively, never in-process; see tests/hil/README.md), so
# a failing HIL test is run again, up to 3 times in all; every failed attempt
# is still printed.
ctest --preset ci -j2 -L hil --repeat until-pass:3 "$@"
