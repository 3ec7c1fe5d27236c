#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# joint_replay_test.sh WITH_VCAN MRM_TRACE MRM_JOINT DATA_DIR
# (b) canplayer plays a golden trace's inputs (NMT, SYNC, SENSOR) into a real
# mrm-joint on vcan0; candump records the bus; `mrm-trace resim` over that
# recording must find the live joint's COMMAND frames equal to the re-run
# firmware's. Label hil (tools/with-vcan).
set -uo pipefail
with_vcan=$1 trace=$2 joint=$3 data=$4
command -v canplayer >/dev/null || { echo "SKIP: canplayer not installed (can-utils)"; exit 77; }
sit=delighting
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trace_joint.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# Only what the bench master and the sensor boards send: the recorded joints'
# own COMMAND / STATUS / heartbeat frames would be indistinguishable from the
# live joint's.
# One joint (1): under UML a second joint process makes both lose frames.
grep -E ' (000|080|181)#' "$data/${sit}_adrc.log" > "$tmp/inputs.log"
# The cycle byte of the last SYNC (the counter's low byte, first data byte):
# the joint has worked through the replay once it has answered that SYNC.
last_cycle=$(sed -n 's/.* 080#\(..\).*/\1/p' "$tmp/inputs.log" | tail -n 1)
cat > "$tmp/inner.sh" <<INNER
set -u
cd "$tmp"
# A big receive buffer: under UML candump falls behind and the kernel drops
# frames for it (-d writes DROPCOUNT lines, which the parser skips).
# Line-buffered: the wait below counts its lines while it runs.
receivers() { cat /proc/net/can/rcvlist_* 2>/dev/null | grep -c ' raw\$'; }
before=\$(receivers)
stdbuf -oL candump -d -r 8388608 -L vcan0 > live.log & dump=\$!
# The joint starts once candump's socket is in the kernel's receive list.
for i in \$(seq 600); do
  [ "\$(receivers)" -gt "\$before" ] && break
  sleep 0.05  # poll: the kernel's receive list, until candump is in it
done
[ "\$(receivers)" -gt "\$before" ] || { echo "candump did not bind within 30 s"; exit 13; }
"$joint" --joint 1 --can vcan0 --situation $sit --controller adrc --stats joint1.json > joint1.out 2>&1 & j1=\$!
# The joint says "up on" once its socket is bound and its boot-up is out: only then replay.
for i in \$(seq 600); do
  grep -q 'mrm-joint 1: up on' joint1.out && break
  sleep 0.05  # poll: the joint's stderr, until it says it is up
done
grep -q 'mrm-joint 1: up on' joint1.out || { echo "the joint did not come up within 30 s"; exit 13; }
# -t -g 3: one frame every 3 ms instead of the log's timing. Under UML the
# processes cannot keep 3 frames per ms (sockets overflow, frames are lost);
# the joint's firmware is clocked by SYNC, so the pace does not change its
# commands as long as each SENSOR comes within the 20 ms sensor deadline.
canplayer -t -g 10 -I inputs.log || exit 12
# The joint (slow under UML) works through what is still queued: wait for
# its COMMAND answering the last SYNC (MotorTorque 2 bytes, then Cycle).
for i in \$(seq 600); do
  grep -qE ' 201#[0-9A-F]{4}$last_cycle' live.log && break
  sleep 0.1  # poll: candump's log, until the joint's last answer is in it
done
grep -qE ' 201#[0-9A-F]{4}$last_cycle' live.log || { echo "no COMMAND answering SYNC cycle $last_cycle within 60 s"; exit 15; }
kill -TERM \$j1; wait \$j1
# Under load candump lags behind the bus: stop it only once it has logged
# every COMMAND the joint sent (its stats count them), or after 30 s.
want=\$(sed -n 's/.*"commands_sent": *\([0-9]*\).*/\1/p' joint1.json)
for i in \$(seq 300); do
  [ "\$(grep -c ' 201#' live.log)" -ge "\${want:-0}" ] && break
  sleep 0.1  # poll: candump's log, until it holds every COMMAND the joint sent
done
kill -INT \$dump; wait \$dump
exit 0
INNER
"$with_vcan" --timeout 170 -- bash "$tmp/inner.sh"
rc=$?
[[ $rc -eq 2 ]] && { echo "FAIL: with-vcan is missing a dependency (exit 2; tools/setup-deps.sh)"; exit 1; }
[[ $rc -eq 0 ]] || { echo "FAIL: inner script exit $rc"; cat "$tmp"/joint*.out; exit 1; }
cat "$tmp"/joint*.out
# Frames lost on the way (candump's or the joint's socket overflowed) would
# make the comparison meaningless: that must not happen with these buffers,
# so it fails, with the counts, rather than hiding as a skip. A lagging joint,
# held cycles and late samples are not losses: resim models them from the
# recording and compares its counters with the joint's own (--joint-stats).
want=$(grep -c ' 080#' "$tmp/inputs.log"); got=$(grep -c ' 080#' "$tmp/live.log")
if [[ $want -ne $got ]] || grep -q DROPCOUNT "$tmp/live.log" || grep -qE 'rx_overflow=[1-9]' "$tmp/joint1.out"; then
  echo "FAIL: frames were lost: candump has $got of $want SYNC frames, $(grep -c DROPCOUNT "$tmp/live.log") DROPCOUNT lines;"
  echo "      joint: $(grep -oE 'rx_overflow=[0-9]+|stale=[0-9]+' "$tmp/joint1.out" | tr '\n' ' '); load: $(cut -d' ' -f1-3 /proc/loadavg)"
  cp "$tmp/live.log" "${TMPDIR:-/tmp}/trace_joint_replay_failed.log"; echo "kept ${TMPDIR:-/tmp}/trace_joint_replay_failed.log"
  exit 1
fi
"$trace" resim "$tmp/live.log" --situation "$sit" --controller adrc --joint 1 --joint-stats "$tmp/joint1.json"
rc=$?
[[ $rc -eq 0 ]] || { echo "FAIL: the live joint's frames or counters differ from resim"; cp "$tmp/live.log" "${TMPDIR:-/tmp}/trace_joint_replay_failed.log"; cp "$tmp/joint1.json" "${TMPDIR:-/tmp}/trace_joint_replay_failed.json"; echo "kept ${TMPDIR:-/tmp}/trace_joint_replay_failed.log and .json"; }
exit $rc
