#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# jobs_agree.sh MRM_LAB SOURCE_DIR
# The sweep runs in threads: with --jobs 2 every figure must equal --jobs 1's
# bit for bit (nothing shared between runs). 8 s of sadness on every family
# bench, all controllers: also shows each generated bench loads and runs.
set -uo pipefail
lab=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for j in 1 2; do
  "$lab" sweep --family "$src/config/family" --situation sadness --duration 8 --jobs $j \
    --quiet --out "$tmp/j$j" > "$tmp/j$j.txt" || { echo "FAIL: sweep --jobs $j"; cat "$tmp/j$j.txt"; exit 1; }
done
python3 - "$tmp/j1/summary.json" "$tmp/j2/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
drop = ("wall_s", "realtime_factor")
strip = lambda r: {k: v for k, v in r.items() if k not in drop}
ra, rb = [strip(r) for r in a["runs"]], [strip(r) for r in b["runs"]]
assert len(ra) == len(rb) == 3 * len(a["benches"]), (len(ra), len(rb))
bad = [f"{x['bench']}/{x['controller']}" for x, y in zip(ra, rb) if x != y]
if bad:
    sys.exit("FAIL: --jobs 1 and --jobs 2 differ: " + ", ".join(bad))
print(f"ok: {len(ra)} runs on {len(a['benches'])} benches agree bit for bit")
PY
