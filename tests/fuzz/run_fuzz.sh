#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One bounded libFuzzer run (ctest fuzz.<name>): fuzz TARGET for SECONDS from
# the seed corpus SEEDS; what it finds goes to WORK, never into the repository.
#   run_fuzz.sh TARGET SEEDS WORK SECONDS [libFuzzer flags...]
# Fails (nonzero) when libFuzzer reports a crash, leak, timeout or UB; the
# reproducer is WORK/crash-* (printed as hex), to be added under
# tests/fuzz/regressions/<name>/ with a unit test over it.
set -euo pipefail
target=$1 seeds=$2 work=$3 seconds=$4
shift 4
[ -x "$target" ] || { echo "run_fuzz: $target: not an executable" >&2; exit 2; }
[ -d "$seeds" ] || { echo "run_fuzz: $seeds: no seed corpus" >&2; exit 2; }
rm -rf "$work"
mkdir -p "$work/corpus"
status=0
# -timeout: one input running 10 s is a hang; -rss_limit_mb: a leak or blow-up.
# The caller's flags (after SECONDS) come last: -max_len per target.
"$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 \
  -print_final_stats=1 -artifact_prefix="$work/" "$@" "$work/corpus" "$seeds" \
  >"$work/log" 2>&1 || status=$?
# The figures of the run: executions, coverage, corpus.
grep -E '^#[0-9]+.*(DONE|INITED)|stat::number_of_executed_units|stat::peak_rss_mb' "$work/log" || true
if [ "$status" -ne 0 ]; then
  tail -n 60 "$work/log"
  for f in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
    [ -e "$f" ] || continue
    echo "run_fuzz: reproducer $f:"
    od -An -tx1 -v "$f" | head -n 40
  done
  exit 1
fi
