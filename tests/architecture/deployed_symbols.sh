#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The deployed programs link what they deploy: no simulator, loop-analysis,
# bench-loader, trace or lab object in mrm-joint or mrm-master.
#   deployed_symbols.sh BINARY...
set -euo pipefail
forbidden='mrm::(sim|analysis|trace|lab|sweep)::|mrm::config::(load_bench|validate_joint_control)|Plant'
status=0
for bin in "$@"; do
  total=$(nm -C "$bin" | wc -l)
  hits=$(nm -C "$bin" | grep -E "$forbidden" || true)
  count=$(printf '%s' "$hits" | grep -c . || true)
  echo "$(basename "$bin"): $count of $total symbols from the simulator's layers"
  if [ "$count" -ne 0 ]; then
    printf '%s\n' "$hits" | head -20
    status=1
  fi
done
exit $status
