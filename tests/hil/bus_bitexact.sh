#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL: the bus run (mrm-sim + one mrm-joint process per joint on vcan0, in
# lock-step, through `mrm-lab run --bus vcan0` inside tools/with-vcan) gives
# the same CSV, byte for byte, and the same metrics values as the in-process
# run with the same seed. Usage: bus_bitexact.sh BUILD SRC SITUATION DURATION_S
BUILD=$1 SRC=$2 SIT=$3 DUR=$4
source "$(dirname "$0")/hil_common.sh"

make_shifted_config "$HIL_TMP/cfg"
cfg=$HIL_TMP/cfg/bench.yaml
common=(run --config "$cfg" --situation "$SIT" --controller adrc --duration "$DUR" --quiet)

# In-process first (native, about a second): the reference.
"$BUILD/mrm-lab" "${common[@]}" --out "$HIL_TMP/inproc" >"$HIL_TMP/inproc.txt" 2>&1 ||
  { cat "$HIL_TMP/inproc.txt"; die "in-process run failed"; }
start=$SECONDS
"$SRC/tools/with-vcan" --timeout $((DUR * 30 + 60)) -- \
  "$BUILD/mrm-lab" "${common[@]}" --bus vcan0 --out "$HIL_TMP/bus" >"$HIL_TMP/bus.txt" 2>&1 ||
  { cat "$HIL_TMP/bus.txt"; die "bus run failed"; }
note "bus run: ${DUR} s simulated in $((SECONDS - start)) s wall (UML boot included)"

csv=${SIT}_adrc.csv
rows=$(($(wc -l <"$HIL_TMP/inproc/$csv") - 1))
[[ $rows -eq $((DUR * 1000)) ]] || die "in-process CSV has $rows rows, expected $((DUR * 1000))"
if ! cmp "$HIL_TMP/inproc/$csv" "$HIL_TMP/bus/$csv"; then
  cat "$HIL_TMP/bus.txt"  # mrm-lab's report of held cycles / timeouts, if any
  diff "$HIL_TMP/inproc/$csv" "$HIL_TMP/bus/$csv" | head -n 4
  die "$csv differs between in-process and bus runs"
fi
note "CSV identical: $rows cycles from t = 0"

metrics_values "$HIL_TMP/inproc/metrics.json" >"$HIL_TMP/m_inproc.json"
metrics_values "$HIL_TMP/bus/metrics.json" >"$HIL_TMP/m_bus.json"
diff "$HIL_TMP/m_inproc.json" "$HIL_TMP/m_bus.json" || die "metrics values differ"
events=$(jq '[.[].events | length] | add' "$HIL_TMP/bus/metrics.json")
[[ $events -ge 1 ]] || die "no disturbance event inside the run window"
note "metrics identical ($events disturbance event records in the window)"
jq -r '.[] | "  joint \(.joint): max|e| \(.max_abs_pos_err_rad) rad, rms e \(.rms_pos_err_rad) rad"' \
  "$HIL_TMP/bus/metrics.json"
note PASS
