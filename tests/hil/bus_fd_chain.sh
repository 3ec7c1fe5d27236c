#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL, CAN FD: the 6-joint chain (config/chain_6joint.yaml, bus.format fd) on
# one CAN FD vcan bus (mrm-sim --modules-only, six mrm-joint, mrm-master in
# lock-step through `mrm-lab run --bus vcan0`) gives the in-process CSV byte
# for byte; candump's log of the bus holds only CAN FD frames with BRS, each
# as config/mrm_fd.dbc declares it, one SYNC, SENSOR and COMMAND per joint and
# cycle; and the load of that traffic, per control cycle at 1 kHz (mrm-trace
# busload FILE), is what `mrm-trace busload --config` plans for the bench.
# Usage: bus_fd_chain.sh BUILD SRC CHECKER DURATION_S
BUILD=$1 SRC=$2 CHECKER=$3 DUR=$4
source "$(dirname "$0")/hil_common.sh"

make_shifted_config "$HIL_TMP/cfg" "$SRC/config/chain_6joint.yaml"
cfg=$HIL_TMP/cfg/bench.yaml
grep -q '^  format: fd ' "$cfg" || die "config/chain_6joint.yaml does not declare bus.format fd"
"$BUILD/mrm-lab" run --config "$cfg" --situation delighting --controller adrc --duration "$DUR" \
  --quiet --out "$HIL_TMP/inproc" >"$HIL_TMP/inproc.txt" 2>&1 ||
  { cat "$HIL_TMP/inproc.txt"; die "in-process run failed"; }
start=$SECONDS
"$SRC/tools/with-vcan" --timeout $((DUR * 240 + 120)) -- \
  bash "$(dirname "$0")/interop_inner.sh" "$BUILD" "$cfg" "$DUR" "$HIL_TMP" ||
  { cat "$HIL_TMP/run.txt"; die "FD bus run failed"; }
note "6 joints on one CAN FD bus: ${DUR} s simulated in $((SECONDS - start)) s wall"
grep WARNING "$HIL_TMP/run.txt" && die "the bus run reported anomalies"
same_as_inproc "$HIL_TMP/inproc" "$HIL_TMP/run" delighting_adrc.csv $((DUR * 1000)) 6

logs=("$HIL_TMP"/candump-*.log)
[[ -f ${logs[0]} ]] || die "candump -l wrote no log"
grep -q DROPCOUNT "${logs[0]}" && die "candump dropped frames; the counts cannot be checked"
cycles=$((DUR * 1000))
expect=(--expect SYNC=$cycles --at-least NMT=2)
for j in 1 2 3 4 5 6; do
  expect+=(--expect SENSOR_J$j=$cycles --expect COMMAND_J$j=$((cycles + 1)) --at-least HEARTBEAT_J$j=2)
done
"$CHECKER" --dbc "$SRC/config/mrm_fd.dbc" --log "${logs[0]}" "${expect[@]}" ||
  die "the candump log does not match config/mrm_fd.dbc (every frame CAN FD with BRS)"
cp "${logs[0]}" "$HIL_TMP/fd.log"
# What the bench's guards must cover here (sensor deadline, lock-step and SYNC timeouts).
python3 "$(dirname "$0")/bus_gaps.py" "$HIL_TMP/fd.log" || die "no waits measured"

# Measured against planned: the bus time of each SYNC-to-SYNC cycle at 1 kHz.
planned=$("$BUILD/mrm-trace" busload --config "$cfg" | awk '$1 == "(one" {print $7}' | tr -d %)
measured=$("$BUILD/mrm-trace" busload "$HIL_TMP/fd.log" --rate 1000 |
  sed -n 's/.*: load \([0-9.]*\)% on average.*/\1/p')
[[ -n $planned && -n $measured ]] || die "no load figures (planned '$planned', measured '$measured')"
note "FD bus load at 1 kHz: planned ${planned}%, measured ${measured}% (per cycle, worst-case stuffing)"
awk -v p="$planned" -v m="$measured" 'BEGIN { d = p - m; exit !(d < 0.5 && d > -0.5) }' ||
  die "measured load ${measured}% is not the planned ${planned}%"
note PASS
