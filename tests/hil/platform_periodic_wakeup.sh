#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The VM's periodic wake-up against the host's, without any of this project's
# code: a 1 kHz periodic thread (cyclictest, rt-tests) on the host and inside
# user-mode Linux (tools/with-vcan's VM), the same minute, and its worst
# wake-up latency in each. It is what the real-time HIL tests must allow for
# (faults.vcan.sim_stop_realtime's N: the VM's whole kernel is one host
# process, woken by the host's scheduler on a 100 Hz tick).
#   tests/hil/platform_periodic_wakeup.sh [SECONDS]     (default 30)
# Prints one line per place and the ratio; exit 0 (a measurement, not a test),
# 2 if cyclictest or the VM is missing.
set -uo pipefail
secs=${1:-30}
case "$secs" in ''|*[!0-9]*) echo "platform_periodic_wakeup: SECONDS '$secs' is not a whole number" >&2; exit 2 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
command -v cyclictest >/dev/null || { echo "platform_periodic_wakeup: cyclictest not found (apt-get install rt-tests)" >&2; exit 2; }
loops=$((secs * 1000))
# -i 1000: 1 ms period; -l: periods; -q: summary only; no -p (no real-time
# priority: neither the VM nor the joints here have one), one thread.
run_ct() { cyclictest -t1 -i 1000 -l "$loops" -q -m 2>&1 | sed -n 's/.*Min: *\([0-9]*\).*Avg: *\([0-9]*\).*Max: *\([0-9]*\).*/\1 \2 \3/p'; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/periodic.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg); $loops periods of 1 ms in each place"
run_ct >"$tmp/host" &
host_pid=$!
"$here/../../tools/with-vcan" --force-uml --timeout $((secs * 20 + 120)) -- \
  bash -c "$(declare -f run_ct); loops=$loops; run_ct" >"$tmp/uml" 2>"$tmp/uml.err"
rc=$?
wait "$host_pid"
[ "$rc" = 0 ] || { echo "platform_periodic_wakeup: the VM run failed (with-vcan exit $rc):" >&2; cat "$tmp/uml.err" >&2; exit 2; }
read -r hmin havg hmax <"$tmp/host" || true
read -r umin uavg umax <"$tmp/uml" || true
[ -n "${hmax:-}" ] && [ -n "${umax:-}" ] || { echo "platform_periodic_wakeup: no cyclictest summary (host '${hmax:-}', VM '${umax:-}')" >&2; exit 2; }
printf 'host            min %8d us  avg %8d us  max %10d us\n' "$hmin" "$havg" "$hmax"
printf 'user-mode Linux min %8d us  avg %8d us  max %10d us\n' "$umin" "$uavg" "$umax"
awk -v h="$hmax" -v u="$umax" 'BEGIN { printf "VM max / host max = %.1f; VM max = %.1f periods of 1 ms\n", (h > 0 ? u / h : 0), u / 1000 }'
