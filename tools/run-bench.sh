#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main command of the README: installs what is missing, builds, and runs
# the paper's three emotional-pHRI situations
#   1. in one process with every controller (full 120 s each, the fast path),
#   2. on a real CAN bus (vcan0; inside user-mode Linux where the kernel has
#      no CAN): mrm-master (lock-step SYNC, NMT), mrm-sim --modules-only and
#      one mrm-joint process per joint,
#      the three situations side by side, each checked bit for bit against 1.,
#   3. and writes the report (figures + metrics table); each bus trace is kept
#      beside its run's metrics, also as MCAP (mrm-trace export --mcap).
#   tools/run-bench.sh [--bus-duration S] [--out DIR] [--no-bus]
set -euo pipefail
cd "$(dirname "$0")/.."
bus_duration=40
out=results
bus=1
while [ $# -gt 0 ]; do
  case "$1" in
    --bus-duration) bus_duration="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --no-bus) bus=0; shift ;;
    -h|--help) sed -n '3,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run-bench: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
tools/setup-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default --target mrm-tools

echo "== 1. in-process: 3 situations x 3 controllers, 120 s each"
build/mrm-lab run --situation all --controller all --out "$out/inproc"

if [ "$bus" = 1 ]; then
  echo "== 2. on vcan0: mrm-master + mrm-sim (modules) + 2 mrm-joint processes per situation, lock-step, ${bus_duration} s each"
  mkdir -p "$out/bus"
  pids=()
  for s in delighting sadness fusion; do
    tools/with-vcan -- build/mrm-lab run --bus vcan0 --situation "$s" --controller adrc \
      --duration "$bus_duration" --out "$out/bus/$s" --quiet >"$out/bus-$s.log" 2>&1 &
    pids+=($!)
  done
  fail=0
  for p in "${pids[@]}"; do wait "$p" || fail=1; done
  for s in delighting sadness fusion; do
    tail -n 3 "$out/bus-$s.log" | head -n 2
    rows=$(awk -v d="$bus_duration" 'BEGIN { printf "%d", d * 1000 + 1 }')
    if cmp -s <(head -n "$rows" "$out/inproc/${s}_adrc.csv") "$out/bus/$s/${s}_adrc.csv"; then
      echo "   $s: the bus run equals the in-process run bit for bit ($((rows - 1)) cycles)"
    else
      echo "   $s: the bus run DIFFERS from the in-process run" >&2
      fail=1
    fi
    # Every anomaly counter of every process (held, late, rejected, socket
    # overflows, tx failures, lock-step timeouts, ...): printed, and all zero.
    m="$out/bus/$s/metrics.json"
    if [ -f "$m" ]; then
      echo "   $s: counters: $(jq -r '.[0].anomalies | to_entries[] | .key as $p |
        .value | to_entries[] | "\($p).\(.key)=\(.value)"' "$m" | tr '\n' ' ')"
      nonzero=$(jq '[.[0].anomalies[][] | select(. != 0)] | length' "$m")
      warnings=$(jq '.[0].warnings | length' "$m")
      if [ "$nonzero" != 0 ] || [ "$warnings" != 0 ]; then
        echo "   $s: $nonzero nonzero counters, $warnings warnings:" >&2
        jq -r '.[0].warnings[]' "$m" | sed 's/^/     /' >&2
        fail=1
      fi
    else
      echo "   $s: no metrics.json" >&2
      fail=1
    fi
    # The bus trace as MCAP (Foxglove Studio) beside the run's report, read
    # back by the format's reference reader (tests/npm/check_mcap.js).
    t="$out/bus/$s/${s}_adrc_bus.log"
    if build/mrm-trace export --mcap "$out/bus/$s/${s}_adrc.mcap" "$t" >/dev/null &&
      build/mrm-trace decode "$t" >"$out/bus/$s/decode.txt" &&
      node tests/npm/check_mcap.js "$out/bus/$s/${s}_adrc.mcap" "$t" "$out/bus/$s/decode.txt"; then
      rm -f "$out/bus/$s/decode.txt"
    else
      echo "   $s: the MCAP export of $t failed" >&2
      fail=1
    fi
  done
  [ "$fail" = 0 ] || { echo "run-bench: the bus part failed; logs in $out/bus-*.log" >&2; exit 1; }
fi

if [ -x tools/make-report ]; then
  echo "== 3. report"
  tools/make-report "$out/inproc"
fi
