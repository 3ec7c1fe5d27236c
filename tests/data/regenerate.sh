#!/usr/bin/env bash
# Regenerates the golden bench traces and their expected metrics:
#   tests/data/<situation>_adrc.log   1.2 s of the bench per situation (candump -l format)
#   tests/data/<situation>_baseline-{sgn,sat}.log   the same for the baselines (the
#                                     Cortex-M7 replay, firmware/mcu, checks every controller)
#   tests/data/expected.json          analyze thresholds (one small file)
# Run after a deliberate change of the control law or the plant:
#   tests/data/regenerate.sh [BUILD_DIR]     (default: build)
#
# Source: `mrm-trace synth`, the in-process lock-step bench (the same
# JointModule firmware, SimEndpoint and codec as a bus run) logging every frame
# it exchanges. Not a vcan recording under UML because that is not
# reproducible: under UML a bus cycle takes ~20 ms, joints sometimes run a
# cycle on held data at their 20 ms sensor deadline, and the plant then
# diverges, so two recordings of the same run differ. `mrm-trace record` on a
# bench gives the same frame contents whenever no deadline is missed.
#
# Thresholds: each metric's "max" is 1.25 x the value measured now; the check
# fails above it (regression) and below max / better_factor (= 0.625 x now:
# much better means the threshold has gone slack, so regenerate).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
trace="$build/mrm-trace"
[[ -x "$trace" ]] || { echo "regenerate.sh: $trace not built (cmake --build $build --target mrm-trace)" >&2; exit 2; }
duration=1.2
settle=0.2
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for sit in delighting sadness fusion; do
  "$trace" synth --situation "$sit" --controller adrc --duration "$duration" --out "$here/${sit}_adrc.log"
  "$trace" resim "$here/${sit}_adrc.log" --situation "$sit" --controller adrc >/dev/null
  "$trace" analyze "$here/${sit}_adrc.log" --situation "$sit" --settle "$settle" --json "$tmp/$sit.json" >/dev/null
  for ctl in baseline-sgn baseline-sat; do
    "$trace" synth --situation "$sit" --controller "$ctl" --duration "$duration" --out "$here/${sit}_${ctl}.log"
    "$trace" resim "$here/${sit}_${ctl}.log" --situation "$sit" --controller "$ctl" >/dev/null
  done
done
python3 - "$tmp" "$here/expected.json" "$settle" <<'PY'
import json, sys, math
tmp, out, settle = sys.argv[1], sys.argv[2], float(sys.argv[3])
keys = ["max_abs_pos_err_rad", "rms_pos_err_rad", "rms_vel_err_rad_s", "torque_tv_nm_s"]
def up(v):  # 1.25 x, rounded up to 3 significant digits
    if v <= 0: return 0.0
    x = 1.25 * v
    e = math.floor(math.log10(x)) - 2
    return math.ceil(x / 10**e) * 10**e
runs = {}
for sit in ["delighting", "sadness", "fusion"]:
    m = json.load(open(f"{tmp}/{sit}.json"))
    runs[f"{sit}_adrc"] = {
        "trace": f"{sit}_adrc.log", "situation": sit, "controller": "adrc", "settle_s": settle,
        "joints": [dict({"joint": j["joint"]}, **{k: {"max": float(f"{up(j[k]):.3g}")} for k in keys})
                   for j in m["joints"]]}
doc = {"note": "mrm-trace analyze --expect thresholds of the golden traces; written by "
               "tests/data/regenerate.sh. A metric fails above max (regression) or below "
               "max / better_factor (threshold gone slack: regenerate). Measured states.",
       "better_factor": 2.0, "runs": runs}
with open(out + ".tmp", "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")
import os; os.replace(out + ".tmp", out)
PY
ls -l "$here"/*.log "$here/expected.json"
