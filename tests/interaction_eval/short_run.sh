#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# mrm-lab interaction end to end, short: two members, one situation, both
# modes, two seeds, 30 s, the first seed again with yielding on. Asserts what
# a short run can establish: every file written, one CSV row per case and
# detector, both detectors scored on the same ground truth, the quiet hours
# the report states are the CSV's, the same command gives the same figures,
# the yielding section is there, and the picture is a PNG.
set -euo pipefail
lab="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
args=(interaction --family "$src/config/family" --members j2_fric_x0_5,j3_light_end
      --situation sadness --modes A,B --seeds 2 --duration 30 --yield-seeds 1 --quiet)
"$lab" "${args[@]}" --out "$tmp/a" >"$tmp/a.txt"
"$lab" "${args[@]}" --out "$tmp/b" --no-picture >/dev/null
for f in interaction.md interaction.csv interaction.gp interaction.png; do
  [[ -s "$tmp/a/$f" ]] || { echo "FAIL: $f not written"; exit 1; }
done
head -c 8 "$tmp/a/interaction.png" | od -An -c | grep -q 'P   N   G' || { echo "FAIL: not a PNG"; exit 1; }
cmp "$tmp/a/interaction.csv" "$tmp/b/interaction.csv" || { echo "FAIL: not reproducible"; exit 1; }
grep -q '^## Yielding on beating' "$tmp/a/interaction.md" || { echo "FAIL: no yielding section"; exit 1; }
grep -q '^## The targets (monitor)' "$tmp/a.txt" || { echo "FAIL: no targets on screen"; exit 1; }
python3 - "$tmp/a/interaction.csv" "$tmp/a/interaction.md" <<'PY'
import csv, re, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 2 * 1 * 2 * 2 * 2, f"rows: {len(rows)}"
cases = {}
for r in rows:
    cases.setdefault((r["member"], r["situation"], r["mode"], r["seed"]), {})[r["detector"]] = r
for k, d in cases.items():
    m, b = d["monitor"], d["baseline"]
    assert int(m["events"]) > 0, k
    assert m["events"] == b["events"] and m["quiet_s"] == b["quiet_s"], k
    assert int(m["detected"]) <= int(m["events"]), k
# The same seed is the same events on every member and mode: per joint alike.
per_joint = {}
for (mem, sit, mode, seed), d in cases.items():
    joints = 2 if mem.startswith("j2") else 3
    per_joint.setdefault(seed, set()).add(int(d["monitor"]["events"]) // joints)
assert all(len(v) == 1 for v in per_joint.values()), per_joint
quiet_h = sum(float(r["quiet_s"]) for r in rows if r["detector"] == "monitor") / 3600
md = open(sys.argv[2]).read()
m = re.search(r"quiet motion: ([0-9.]+) joint-hours", md)
assert m and abs(float(m.group(1)) - quiet_h) < 0.006, (m and m.group(1), quiet_h)
events = sum(int(r["events"]) for r in rows if r["detector"] == "monitor")
line = [l for l in md.splitlines() if l.startswith("| all | monitor |")][0]
assert int(line.split("|")[3]) == events, line
print(f"ok: {len(cases)} cases, {events} events, {quiet_h:.3f} quiet joint-hours")
PY
echo PASS
