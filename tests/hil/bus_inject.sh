#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# HIL: bad frames injected (mrm-trace inject, at fixed SYNC counters) while the
# bench runs on vcan0 are rejected and counted by the right receiver, and both
# joints keep tracking.
#   joint 1 (its kernel filter passes only NMT, SYNC and SENSOR 0x181):
#     wrong length, bad CRC and a replayed (stale alive counter) SENSOR 0x181
#   mrm-sim (receives everything): unknown id 0x123, and a bad-CRC and a
#     replayed COMMAND 0x202 (joint 2's id, sent by someone else)
# Usage: bus_inject.sh BUILD SRC DURATION_S
BUILD=$1 SRC=$2 DUR=$3
source "$(dirname "$0")/hil_common.sh"
# The shipped bench (make_shifted_config: its own guards; delighting's
# handshake moves to 5.2 s), with short lock-step guards so that a refused
# frame costs little wall time. sync_timeout_s (the bench's 2.0 s) must stay
# above the lock-step timeout: a replayed COMMAND makes mrm-sim wait
# lockstep_timeout_s for that joint's next, now rejected, real command, and
# with both at 0.5 s every joint saw no SYNC for sync_timeout_s: a sync_lost
# fault by a race.
make_shifted_config "$HIL_TMP/cfg"
sed -i -e "s#^\( *lockstep_timeout_s:\) *[0-9.e-]*#\1 0.5#" \
  -e "s#^\( *sensor_deadline_s:\) *[0-9.e-]*#\1 0.25#" "$HIL_TMP/cfg/bench.yaml"
cfg=$HIL_TMP/cfg/bench.yaml
out=$HIL_TMP/bus
mkdir -p "$out"

# The clean reference (in-process, native): the same situation and seed.
"$BUILD/mrm-lab" run --config "$cfg" --situation delighting --controller adrc \
  --duration "$DUR" --quiet --out "$HIL_TMP/clean" >"$HIL_TMP/clean.txt" 2>&1 ||
  { cat "$HIL_TMP/clean.txt"; die "clean in-process run failed"; }

start=$SECONDS
"$SRC/tools/with-vcan" --timeout $((DUR * 30 + 90)) -- \
  bash "$(dirname "$0")/inject_inner.sh" "$BUILD" "$cfg" "$DUR" "$out" ||
  { tail -n 5 "$out"/*.log; die "bench with injection failed"; }
note "bench with injection: ${DUR} s simulated in $((SECONDS - start)) s wall"
cat "$out/injected.txt"
for f in sim joint1 joint2; do tail -n 1 "$out/$f.log"; done

count() { grep -c "^$1 " "$out/injected.txt"; }
n_len=$(count sensor_bad_length) n_crc=$(count sensor_bad_crc) n_stale=$(count sensor_stale)
n_unk=$(count unknown_id) n_ccrc=$(count command_bad_crc) n_cstale=$(count command_stale)
grep -q sim_running_after_injection "$out/injected.txt" ||
  die "the run ended before every injection was sent: lengthen DURATION_S"
((n_len == 2 && n_crc == 2 && n_stale == 2 && n_unk == 2 && n_ccrc == 2 && n_cstale == 2)) ||
  die "not every injection was sent (see above)"

j1=$out/joint1.json j2=$out/joint2.json sim=$out/sim.json
get() { jq -r ".$2" "$1"; }
check() {  # FILE FIELD OP VALUE
  local v
  v=$(get "$1" "$2")
  test "$v" "$3" "$4" || die "$(basename "$1") $2 = $v, expected $3 $4"
  note "  $(basename "$1") $2 = $v ($3 $4)"
}
# Joint 1: lengths and CRCs are exact (nothing else produces them). A replayed
# frame with an old counter re-anchors the receiver, so the next real frame
# may be rejected too: stale counts 1-2 per replay.
check "$j1" bad_length -eq "$n_len"
check "$j1" bad_crc -eq "$n_crc"
check "$j1" stale -ge "$n_stale"
check "$j1" stale -le $((2 * n_stale))
check "$j1" rejected_frames -eq "$(($(get "$j1" bad_length) + $(get "$j1" bad_crc) + $(get "$j1" stale)))"
# Joint 2 saw none of it (its filter), and nothing is counted there.
check "$j2" rejected_frames -eq 0
# The simulator: the unknown id, and the forged joint 2 commands.
check "$sim" unknown_id -eq "$n_unk"
check "$sim" bad_crc -eq "$n_ccrc"
check "$sim" stale -ge "$n_cstale"
check "$sim" stale -le $((2 * n_cstale))
check "$sim" watchdog_trips -eq 0
for j in "$j1" "$j2"; do
  [[ $(get "$j" fault) == none ]] || die "$(basename "$j") latched fault $(get "$j" fault)"
done
note "  no joint latched a fault"

# Still tracking, from t = 1 s (after the start transient, before the first
# injection at cycle 1500) to the end. Bound: the clean run's max |q - q_des|
# over the same window plus 10 %, plus 2e-4 rad (26 encoder LSBs): an
# injection costs at most one or two cycles on held sensor data or held
# torque (1 ms each) against a trajectory moving at ~0.1 rad/s, i.e. ~1e-4 rad
# of extra error at worst; a joint that lost tracking (fault: zero torque
# under gravity) is off by 1e-2 rad within tens of ms.
maxerr() {  # CSV JOINT -> max |q - q_des| for t >= 1 s
  awk -F, -v c=$((2 + 8 * ($2 - 1))) 'NR > 1 && $1 >= 1.0 { e = $c - $(c + 1); if (e < 0) e = -e; if (e > m) m = e }
    END { printf "%.9g\n", m }' "$1"
}
for j in 1 2; do
  clean=$(maxerr "$HIL_TMP/clean/delighting_adrc.csv" $j)
  bus=$(maxerr "$out/delighting_adrc.csv" $j)
  bound=$(awk -v c="$clean" 'BEGIN { printf "%.9g", c * 1.1 + 2e-4 }')
  awk -v b="$bus" -v l="$bound" 'BEGIN { exit !(b <= l) }' ||
    die "joint $j: max |q - q_des| $bus rad with injection, bound $bound (clean $clean)"
  m=$(jq ".[$((j - 1))].max_abs_pos_err_rad" "$out/metrics.json")
  mc=$(jq ".[$((j - 1))].max_abs_pos_err_rad" "$HIL_TMP/clean/metrics.json")
  awk -v b="$m" -v c="$mc" 'BEGIN { exit !(b <= c * 1.1 + 2e-4) }' ||
    die "joint $j: metrics max_abs_pos_err_rad $m, clean $mc"
  note "  joint $j: max |q - q_des| $bus rad (t >= 1 s; clean $clean, bound $bound); metrics (t >= 5 s) $m (clean $mc)"
done
note PASS
