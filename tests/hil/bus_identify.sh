#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL, commissioning on the bus: tools/commission --bus vcan0 (mrm-sim plays
# the plant, one mrm-joint per joint, mrm-master identify clocks the bus and
# records it) on bench_2joint with a short excitation, then the same
# command in-process. Both identify every joint, the motion inside the
# limits (mrm-master identify exits 1 on a joint that left them), and the
# identified controller sections are the same: the bus run is lock-step,
# the in-process one the same firmware on the same plant and seed.
# Usage: bus_identify.sh BUILD SRC
BUILD=$1 SRC=$2
source "$(dirname "$0")/hil_common.sh"
short=(--identify-velocity-levels 3 --identify-sweep-hold 0.3 --identify-multisine 3
  --identify-postures 1)
start=$SECONDS
"$SRC/tools/with-vcan" --timeout 1500 -- \
  "$SRC/tools/commission" "$SRC/config/bench_2joint.yaml" --build "$BUILD" --out "$HIL_TMP/bus" \
  --bus vcan0 --duration 2 "${short[@]}" >"$HIL_TMP/bus.txt" 2>&1 ||
  { tr '\r' '\n' <"$HIL_TMP/bus.txt" | tail -n 20; die "commissioning on the bus failed"; }
note "commissioning on vcan0: $((SECONDS - start)) s wall"
"$SRC/tools/commission" "$SRC/config/bench_2joint.yaml" --build "$BUILD" --out "$HIL_TMP/inproc" \
  --duration 2 "${short[@]}" >"$HIL_TMP/inproc.txt" 2>&1 ||
  { tail -n 20 "$HIL_TMP/inproc.txt"; die "commissioning in-process failed"; }
grep -q "mrm-master identify" "$HIL_TMP/bus.txt" && die "mrm-master identify complained"
for f in bus inproc; do
  grep -q '^trace: ' "$HIL_TMP/$f.txt" || die "$f: no identification trace"
  grep -q 'FAULT' "$HIL_TMP/$f.txt" && die "$f: a joint left its limits"
done
# The source line names the trace's path, which differs.
if ! diff <(grep -v '^# Identified by' "$HIL_TMP/inproc/identified/controller.yaml") \
  <(grep -v '^# Identified by' "$HIL_TMP/bus/identified/controller.yaml"); then
  die "the bus run's identification differs from the in-process one"
fi
note "identified on the bus as in-process: $(grep -c 'fc_hat_nm' "$HIL_TMP/bus/identified/controller.yaml") joints"
note PASS
