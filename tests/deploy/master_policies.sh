#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# mrm-master's policies on vcan0 (build tree programs, lock-step):
#   never_boots  joint 2 never starts: the master names it and exits 4
#                after --boot-timeout, sending no SYNC;
#   dies         joint 2 is killed (SIGKILL) once the arm is operational:
#                the master reports it LOST within --node-timeout, sends
#                every node pre-operational (joint 1 ends pre-operational,
#                no fault), keeps SYNC for the others and exits 6;
#   emcy         the modules corrupt joint 1's sensor frames (bad CRC for 4
#                cycles from 300): joint 1 latches sensor_invalid and sends an EMCY;
#                the master logs it and sends every node pre-operational
#                (joint 2 ends pre-operational without a fault), exit 6.
# Usage: master_policies.sh BUILD SRC
BUILD=$(cd "$1" && pwd) SRC=$(cd "$2" && pwd)
source "$SRC/tests/hil/hil_common.sh"
T=$HIL_TMP
make_shifted_config "$T/cfg"
"$SRC/tools/with-vcan" --timeout 400 -- \
  bash "$SRC/tests/deploy/master_policies_inner.sh" "$BUILD" "$T/cfg/bench.yaml" "$T" ||
  { tail -n 5 "$T"/*/*.log; die "the policy cases on vcan0 failed to run"; }

# never_boots
C=$T/never_boots
[ "$(cat "$C/master.rc")" = 4 ] || die "never_boots: master exit $(cat "$C/master.rc"), not 4"
grep -q "node 2 sent no heartbeat within 2.0 s on vcan0" "$C/master.log" ||
  die "never_boots: the master did not name node 2: $(tail -n 3 "$C/master.log")"
[ "$(jq -r .syncs "$C/master.json")" = 0 ] || die "never_boots: SYNC sent without every node"

# dies
C=$T/dies
[ "$(cat "$C/master.rc")" = 6 ] || die "dies: master exit $(cat "$C/master.rc"), not 6"
grep -q "node 2: LOST (no frame for" "$C/master.log" || die "dies: node 2 not reported lost"
grep -q "policy preop-all (cause: node 2" "$C/master.log" || die "dies: no preop-all for node 2"
[ "$(jq -r '.nodes["2"].lost' "$C/master.json")" = true ] || die "dies: master.json: node 2 not lost"
[ "$(jq -r .drive_state "$C/joint1.json")" = ready_to_switch_on ] ||
  die "dies: joint 1 ended $(jq -r .drive_state "$C/joint1.json"), not pre-operational"
[ "$(jq -r .fault "$C/joint1.json")" = none ] || die "dies: joint 1 faulted"
lost_at=$(sed -n 's/.*node 2: LOST (no frame for [0-9]* ms, cycle \([0-9]*\)).*/\1/p' "$C/master.log")
syncs=$(jq -r .syncs "$C/master.json")
[ -n "$lost_at" ] && [ "$syncs" -gt $((lost_at + 10)) ] ||
  die "dies: SYNC did not go on for joint 1 (lost at cycle $lost_at, $syncs SYNC in all)"

# emcy
C=$T/emcy
# The longest silences between SYNCs in the case's bus log: on a failure they
# tell a stalled process (one joint late) from a stalled VM (every timer past).
sync_gaps() {
  python3 - "$C/bus.log" <<'PY'
import re, sys
t = []
for line in open(sys.argv[1], errors="replace"):
    m = re.match(r"\((\d+\.\d+)\) \S+ 080#([0-9A-Fa-f]{8})", line)
    if m:
        t.append((float(m.group(1)), int.from_bytes(bytes.fromhex(m.group(2)), "little")))
gaps = sorted(((b[0] - a[0], a[1], b[1]) for a, b in zip(t, t[1:])), reverse=True)[:5]
print(f"{len(t)} SYNC logged; longest gaps: " +
      ", ".join(f"{g:.2f} s ({a} -> {b})" for g, a, b in gaps))
PY
}
[ "$(cat "$C/master.rc")" = 6 ] || die "emcy: master exit $(cat "$C/master.rc"), not 6; $(sync_gaps)"
grep -q "node 1: EMCY 0x8200 protocol_error (sensor_invalid)" "$C/master.log" ||
  die "emcy: no EMCY logged: $(grep EMCY "$C/master.log"); $(sync_gaps)"
grep -q "policy preop-all (cause: node 1" "$C/master.log" || die "emcy: no preop-all for node 1"
[ "$(jq -r .fault "$C/joint1.json")" = sensor_invalid ] || die "emcy: joint 1 fault $(jq -r .fault "$C/joint1.json")"
[ "$(jq -r .drive_state "$C/joint2.json")" = ready_to_switch_on ] ||
  die "emcy: joint 2 ended $(jq -r .drive_state "$C/joint2.json"), not pre-operational"
[ "$(jq -r .fault "$C/joint2.json")" = none ] || die "emcy: joint 2 faulted"
note "PASS: never_boots (exit 4, node 2 named), dies (node 2 lost, all pre-op, SYNC on), emcy (logged, all pre-op)"
