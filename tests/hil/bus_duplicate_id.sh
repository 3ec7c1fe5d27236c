#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL: two joints with one node id on vcan0, with the master (lock-step,
# mrm-sim --modules-only playing the modules):
#   duplicate  both mrm-joint --joint 1 latch duplicate_node (EMCY 0x8150)
#              within kDuplicateFrames = 3 frames of the other's on their own
#              ids, end with the torque off (drive state fault), and the
#              master halts the arm (exit 6) naming node 1; joint 2 stays
#              healthy;
#   blame      joint 2 killed with the shipped 0.5 s timeouts: joint 1's
#              SYNC watchdog fires (EMCY sync_lost) before the master's node
#              timeout; the halt names node 2, the silent one, not node 1.
# And, on the same bus: SIGHUP stops a joint as SIGTERM does (exit 129,
# stats written); mrm-sim without a master writes no metrics.json (exit 4);
# SIGINT stops mrm-sim's wait for heartbeats at once (exit 130).
# Usage: bus_duplicate_id.sh BUILD SRC
BUILD=$(cd "$1" && pwd) SRC=$(cd "$2" && pwd)
source "$SRC/tests/hil/hil_common.sh"
T=$HIL_TMP
make_shifted_config "$T/cfg"
sed -e "s#^\( *lockstep_timeout_s:\) *[0-9.e-]*#\1 0.5#" \
  -e "s#^\( *sync_timeout_s:\) *[0-9.e-]*#\1 0.5#" "$T/cfg/bench.yaml" >"$T/cfg/fast.yaml"
grep -q 'sync_timeout_s: 0.5' "$T/cfg/fast.yaml" || die "no sync_timeout_s in the bench file"
"$SRC/tools/with-vcan" --timeout 400 -- \
  bash "$SRC/tests/hil/duplicate_id_inner.sh" "$BUILD" "$T/cfg/bench.yaml" "$T/cfg/fast.yaml" "$T" ||
  { tail -n 5 "$T"/*/*.log; die "the duplicate-id cases on vcan0 failed to run"; }

get() { jq -r ".$2" "$1"; }
C=$T/duplicate
for j in joint1a joint1b; do
  [ "$(get "$C/$j.json" fault)" = duplicate_node ] ||
    die "duplicate: $j ended with fault $(get "$C/$j.json" fault), not duplicate_node"
  [ "$(get "$C/$j.json" drive_state)" = fault ] ||
    die "duplicate: $j ended $(get "$C/$j.json" drive_state), not fault (torque off)"
  n=$(get "$C/$j.json" foreign_frames)
  ((n >= 3)) || die "duplicate: $j counted $n frames on its own ids"
  note "  $j: fault duplicate_node, drive state fault, $n frames of the other on its ids"
done
[ "$(get "$C/joint2.json" fault)" = none ] || die "duplicate: joint 2 faulted"
[ "$(cat "$C/master.rc")" = 6 ] || die "duplicate: master exit $(cat "$C/master.rc"), not 6"
grep -q "node 1: EMCY 0x8150 can_id_collision (duplicate_node)" "$C/master.log" ||
  die "duplicate: the master logged no duplicate_node EMCY: $(tail -n 5 "$C/master.log")"
grep -q "policy preop-all (cause: node 1" "$C/master.log" ||
  die "duplicate: the halt does not name node 1: $(grep policy "$C/master.log")"
grep -q "halted by a policy (cause: node 1" "$C/master.log" || die "duplicate: no halt line"
note "  master: $(grep -m1 'EMCY 0x8150' "$C/master.log")"
note "  master: $(grep -m1 'policy' "$C/master.log"), exit 6"
# After both EMCYs 0x8150 (0x081#5081...) no COMMAND 0x201 on the bus has
# TorqueEnable set (byte 3, bit 4): two controllers, neither drives.
emcys=0 enabled_after=0 enabled_before=0
while read -r _ _ fr; do
  case $fr in
    081#5081*) emcys=$((emcys + 1)) ;;
    201#*)
      d=${fr#*#}
      if (((16#${d:6:2} & 16) != 0)); then
        if ((emcys >= 2)); then enabled_after=$((enabled_after + 1)); else enabled_before=$((enabled_before + 1)); fi
      fi
      ;;
  esac
done <"$C/bus.log"
((emcys >= 2)) || die "duplicate: $emcys EMCY 0x8150 frames on the bus, not 2"
((enabled_after == 0)) || die "duplicate: $enabled_after COMMAND 0x201 with the torque on after both faults"
note "  bus: $emcys EMCY 0x8150; COMMAND 0x201 with torque on: $enabled_before before, 0 after"

C=$T/blame
[ "$(cat "$C/master.rc")" = 6 ] || die "blame: master exit $(cat "$C/master.rc"), not 6"
first=$(grep -m1 "policy" "$C/master.log")
[[ $first == *"cause: node 2"* ]] || die "blame: the first halt is '$first', not node 2's"
grep -q "node 2: LOST" "$C/master.log" || die "blame: node 2 not reported lost"
note "  blame: $(grep -m1 'node 2: LOST' "$C/master.log"); $first"
grep -q "sync_lost" "$C/master.log" && note "  blame: $(grep -m1 sync_lost "$C/master.log")"

C=$T/duplicate
[ "$(cat "$C/joint2.rc")" = 129 ] || die "SIGHUP: joint 2 exit $(cat "$C/joint2.rc"), not 129"
[ "$(get "$C/joint2.json" fault)" = none ] || die "SIGHUP: joint 2 wrote no stats"
note "  SIGHUP: joint 2 exit 129, stats written"
[ "$(cat "$T/nomaster/sim.rc")" = 4 ] || die "no master: mrm-sim exit $(cat "$T/nomaster/sim.rc"), not 4"
[ ! -e "$T/nomaster/metrics.json" ] || die "no master: mrm-sim wrote a metrics.json"
ls "$T/nomaster"/*.csv >/dev/null 2>&1 && die "no master: mrm-sim wrote a CSV"
note "  no master: mrm-sim exit 4, no metrics.json, no CSV: $(tail -n 1 "$T/nomaster/sim.log")"
[ "$(cat "$T/interrupted/sim.rc")" = 130 ] ||
  die "SIGINT while waiting for heartbeats: mrm-sim exit $(cat "$T/interrupted/sim.rc"), not 130"
ms=$(cat "$T/interrupted/stop_ms")
# The wait blocks 100 ms at a time; the rest is process wake-ups inside
# user-mode Linux (272 and 1012 ms measured). Before, the stop waited out
# the whole --wait-joints (60 s here).
((ms < 5000)) || die "SIGINT while waiting for heartbeats: mrm-sim took $ms ms to stop"
[ ! -e "$T/interrupted/metrics.json" ] || die "interrupted: mrm-sim wrote a metrics.json"
note "  SIGINT while mrm-sim waits for heartbeats: exit 130 after $ms ms, nothing written"
note PASS
