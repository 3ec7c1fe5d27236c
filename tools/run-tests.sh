#!/usr/bin/env bash
# The test command of the README: installs what is missing, builds with
# warnings as errors, and runs every test, the hardware-in-the-loop ones on a
# real vcan0 (natively, or inside user-mode Linux: tools/with-vcan).
#   tools/run-tests.sh [ctest args...]     e.g. -L hil, -R control
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-deps.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
ctest --preset ci -j2 "$@"
