#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL, can-utils interop: `candump -l` records the bench's traffic on vcan0
# during a bus run; every frame in that log must parse (mrm_candump) and decode
# through config/mrm.dbc with the DBC's DLC (check_log_against_dbc), and the
# frame counts must match the run: one SYNC, one SENSOR and one COMMAND per
# joint and cycle, STATUS and heartbeat of both joints.
# Usage: bus_candump.sh BUILD SRC CHECKER DURATION_S
BUILD=$1 SRC=$2 CHECKER=$3 DUR=$4
source "$(dirname "$0")/hil_common.sh"
cfg=$SRC/config/bench_2joint.yaml

start=$SECONDS
"$SRC/tools/with-vcan" --timeout $((DUR * 30 + 60)) -- \
  bash "$(dirname "$0")/interop_inner.sh" "$BUILD" "$cfg" "$DUR" "$HIL_TMP" ||
  { cat "$HIL_TMP/run.txt"; die "bus run with candump failed"; }
note "bus run with candump: ${DUR} s simulated in $((SECONDS - start)) s wall"
logs=("$HIL_TMP"/candump-*.log)
[[ -f ${logs[0]} ]] || die "candump -l wrote no log"
note "candump log: $(wc -l <"${logs[0]}") lines; first: $(head -n 1 "${logs[0]}")"

if grep -q DROPCOUNT "${logs[0]}"; then
  grep DROPCOUNT "${logs[0]}" | tail -n 1
  die "candump itself dropped frames (its socket buffer overflowed); the counts cannot be checked"
fi
cycles=$((DUR * 1000))
# COMMAND: one per cycle, plus the amplifier-off each joint sends as it exits.
# Heartbeats: at least the boot-up ones; STATUS: one per 100 cycles.
"$CHECKER" --dbc "$SRC/config/mrm.dbc" --log "${logs[0]}" \
  --expect SYNC=$cycles --expect SENSOR_J1=$cycles --expect SENSOR_J2=$cycles \
  --expect COMMAND_J1=$((cycles + 1)) --expect COMMAND_J2=$((cycles + 1)) \
  --at-least NMT=2 --at-least HEARTBEAT_J1=2 --at-least HEARTBEAT_J2=2 \
  --at-least STATUS_J1=$((cycles / 100 - 1)) --at-least STATUS_J2=$((cycles / 100 - 1)) ||
  die "the candump log does not match config/mrm.dbc"
note PASS
