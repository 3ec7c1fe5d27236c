#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL, several buses: the 12-joint chain (config/chain_12joint.yaml: joints
# 1-6 on one CAN FD bus, 7-12 on another) on vcan0 and vcan1 (`mrm-lab run
# --bus vcan0,vcan1`: mrm-sim and mrm-master on both buses, each mrm-joint on
# its own; the master sends every bus's SYNC from one loop) gives the
# in-process CSV byte for byte, with no anomaly in any process; and the same
# arm on one bus is refused, as its traffic would not fit.
# Usage: bus_two_fd_buses.sh BUILD SRC DURATION_S
BUILD=$1 SRC=$2 DUR=$3
source "$(dirname "$0")/hil_common.sh"

make_shifted_config "$HIL_TMP/cfg" "$SRC/config/chain_12joint.yaml"
cfg=$HIL_TMP/cfg/bench.yaml
args=(--situation delighting --controller adrc --duration "$DUR" --quiet)
common=(run --config "$cfg" "${args[@]}")
"$BUILD/mrm-lab" "${common[@]}" --out "$HIL_TMP/inproc" >"$HIL_TMP/inproc.txt" 2>&1 ||
  { cat "$HIL_TMP/inproc.txt"; die "in-process run failed"; }

# Refused before anything starts: one interface for a bench of two buses, and
# the 12 joints squeezed onto one FD bus.
out=$("$BUILD/mrm-lab" "${common[@]}" --bus vcan0 --out "$HIL_TMP/x" 2>&1); rc=$?
[[ $rc -eq 2 ]] && grep -q "1 interface(s) for .*which has 2 bus(es)" <<<"$out" ||
  die "one interface for two buses: exit $rc: $out"
sed -e '/^  buses:/,/^    - {interface: can1/d' "$cfg" >"$HIL_TMP/cfg/onebus.yaml"
out=$("$BUILD/mrm-lab" run --config "$HIL_TMP/cfg/onebus.yaml" "${args[@]}" --bus vcan0 \
  --out "$HIL_TMP/x" 2>&1); rc=$?
[[ $rc -eq 2 ]] && grep -q "refused: .*onebus.yaml: vcan0: 12 joints load it" <<<"$out" ||
  die "12 joints on one FD bus not refused: exit $rc: $out"
note "refused: $(grep 'refused' <<<"$out" | head -n 1)"

start=$SECONDS
"$SRC/tools/with-vcan" --iface vcan0 --iface vcan1 --timeout $((DUR * 480 + 120)) -- \
  "$BUILD/mrm-lab" "${common[@]}" --bus vcan0,vcan1 --out "$HIL_TMP/bus" >"$HIL_TMP/bus.txt" 2>&1 ||
  { cat "$HIL_TMP/bus.txt"; die "bus run on two buses failed"; }
note "12 joints on two CAN FD buses: ${DUR} s simulated in $((SECONDS - start)) s wall"
grep WARNING "$HIL_TMP/bus.txt" && die "the bus run reported anomalies"
same_as_inproc "$HIL_TMP/inproc" "$HIL_TMP/bus" delighting_adrc.csv $((DUR * 1000)) 12
note PASS
