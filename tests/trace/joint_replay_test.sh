#!/usr/bin/env bash
# joint_replay_test.sh WITH_VCAN MRM_TRACE MRM_JOINT DATA_DIR
# (b) canplayer plays a golden trace's inputs (NMT, SYNC, SENSOR) into a real
# mrm-joint on vcan0; candump records the bus; `mrm-trace resim` over that
# recording must find the live joint's COMMAND frames equal to the re-run
# firmware's. Label hil (tools/with-vcan).
set -uo pipefail
with_vcan=$1 trace=$2 joint=$3 data=$4
command -v canplayer >/dev/null || { echo "SKIP: canplayer not installed (can-utils)"; exit 77; }
sit=delighting
tmp=$(mktemp -d /tmp/trace_joint.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
# Only what the bench master and the sensor boards send: the recorded joints'
# own COMMAND / STATUS / heartbeat frames would be indistinguishable from the
# live joint's.
grep -E ' (000|080|18[0-9A-F]|19[0-9A-F]|1A[0-9A-F]|1B[0-9A-F])#' "$data/${sit}_adrc.log" | head -n 1800 > "$tmp/inputs.log"
cat > "$tmp/inner.sh" <<INNER
set -u
cd "$tmp"
candump -L vcan0 > live.log & dump=\$!
"$joint" --joint 1 --can vcan0 --situation $sit --controller adrc > joint1.out 2>&1 & j1=\$!
"$joint" --joint 2 --can vcan0 --situation $sit --controller adrc > joint2.out 2>&1 & j2=\$!
sleep 1
canplayer -I inputs.log || exit 12
sleep 0.2
kill -TERM \$j1 \$j2; wait \$j1 \$j2
sleep 0.2
kill -INT \$dump; wait \$dump
exit 0
INNER
"$with_vcan" --timeout 170 -- bash "$tmp/inner.sh"
rc=$?
[[ $rc -eq 77 || $rc -eq 2 ]] && { echo "SKIP: no vcan (with-vcan exit $rc)"; exit 77; }
[[ $rc -eq 0 ]] || { echo "FAIL: inner script exit $rc"; cat "$tmp"/joint*.out; exit 1; }
cat "$tmp"/joint*.out
"$trace" resim "$tmp/live.log" --situation "$sit" --controller adrc
rc=$?
[[ $rc -eq 0 ]] || { echo "FAIL: the live joints' commands differ from resim"; cp "$tmp/live.log" /tmp/trace_joint_replay_failed.log; echo "kept /tmp/trace_joint_replay_failed.log"; }
exit $rc
