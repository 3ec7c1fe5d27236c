#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian packages, installed into a scratch root, run one arm on vcan0:
#   1. cpack builds mrm-arm and mrm-bench from BUILD (after the manual pages
#      and the changelog); dpkg -x unpacks both into ROOT;
#   2. the installed programs hold no path of the source tree, and find
#      their bench file by the search order (MRM_CONFIG here);
#   3. inside tools/with-vcan: the installed mrm-sim --modules-only, one
#      installed mrm-joint per joint (the unit's command line, lock-step,
#      vcan0) and the installed mrm-master (lock-step SYNC);
#   4. checks: the master starts every node ("arm operational"),
#      `mrm-master status` shows both operational, the run tracks (the
#      time series equals the installed mrm-lab's in-process run, byte for
#      byte but the x3 column only the joints know), and it stops cleanly:
#      every process exits 0, the master ends every node pre-operational,
#      no fault, no missed command, no lock-step timeout.
# Usage: installed_arm.sh BUILD SRC DURATION_S
BUILD=$(cd "$1" && pwd) SRC=$(cd "$2" && pwd) DUR=$3
source "$SRC/tests/hil/hil_common.sh"
command -v dpkg-deb >/dev/null || die "dpkg-deb missing"
T=$HIL_TMP
# cpack packages the manual pages and changelog the package target builds.
cmake --build "$BUILD" --target mrm-package-files >"$T/files.log" 2>&1 ||
  { cat "$T/files.log"; die "cmake --build --target mrm-package-files"; }
cpack --config "$BUILD/CPackConfig.cmake" -B "$T/pkg" >"$T/cpack.log" 2>&1 ||
  { cat "$T/cpack.log"; die "cpack"; }
arm=$(ls "$T"/pkg/mrm-arm_*.deb) || die "no mrm-arm .deb in $T/pkg"
bench=$(ls "$T"/pkg/mrm-bench_*.deb) || die "no mrm-bench .deb in $T/pkg"
ROOT=$T/root
for deb in "$arm" "$bench"; do dpkg-deb -x "$deb" "$ROOT" || die "dpkg-deb -x $deb"; done
BIN=$ROOT/usr/bin
for p in mrm-master mrm-joint mrm-sim mrm-lab; do [ -x "$BIN/$p" ] || die "the packages have no /usr/bin/$p"; done
dpkg-deb -e "$arm" "$T/control"
grep -qx /etc/mrm/bench_2joint.yaml "$T/control/conffiles" || die "/etc/mrm/bench_2joint.yaml is no conffile of $arm"
# Nothing of the build machine's source tree compiled in.
for p in "$BIN"/mrm-*; do
  if grep -q -F -- "$SRC/config" "$p"; then die "$p holds the path $SRC/config"; fi
done
# Without --config and MRM_CONFIG, a program looks in /etc/mrm and names the
# search when nothing is there.
if [ ! -e /etc/mrm/bench_2joint.yaml ]; then
  msg=$(env -u MRM_CONFIG "$BIN/mrm-master" run --can vcan0 2>&1) && die "mrm-master ran without a bench file"
  grep -q "no bench file: --config not given, MRM_CONFIG unset, no /etc/mrm/bench_2joint.yaml" <<<"$msg" ||
    die "mrm-master without a bench file said: $msg"
fi
# The installed bench as installed, its own lock-step guards included (the
# longest waits in UML at load 16 were a fifth of them: docs/soak.md).
CFG=$T/etc-mrm/bench_2joint.yaml
mkdir -p "$T/etc-mrm" && cp "$ROOT"/etc/mrm/*.yaml "$T/etc-mrm/"
grep -q 'lockstep_timeout_s:' "$CFG" || die "the installed bench has no lockstep_timeout_s"

# The reference: the installed mrm-lab, in-process.
MRM_CONFIG=$CFG "$BIN/mrm-lab" run --situation delighting --controller adrc --duration "$DUR" \
  --out "$T/inproc" --quiet >"$T/inproc.log" 2>&1 || { cat "$T/inproc.log"; die "mrm-lab in-process"; }

OUT=$T/bus
mkdir -p "$OUT"
"$SRC/tools/with-vcan" --timeout $((DUR * 60 + 120)) -- \
  env MRM_CONFIG="$CFG" bash "$SRC/tests/deploy/installed_arm_inner.sh" "$BIN" "$DUR" "$OUT" ||
  { tail -n 5 "$OUT"/*.log; die "the installed arm on vcan0 failed"; }

grep -q "arm operational" "$OUT/master.log" || die "the master never started the arm"
for j in 1 2; do
  grep -E "^$j +operational +operation_enabled +none" "$OUT/status.txt" >/dev/null ||
    { cat "$OUT/status.txt"; die "mrm-master status did not show node $j operational"; }
  [ "$(jq -r .fault "$OUT/joint$j.json")" = none ] || die "joint $j ended in a fault"
  [ "$(jq -r .drive_state "$OUT/joint$j.json")" = ready_to_switch_on ] ||
    die "joint $j did not end pre-operational: $(jq -r .drive_state "$OUT/joint$j.json")"
  [ "$(jq -r .held_cycles "$OUT/joint$j.json")" = 0 ] || die "joint $j ran held cycles"
done
cycles=$((DUR * 1000))
[ "$(jq -r .syncs "$OUT/master.json")" = "$cycles" ] || die "master sent $(jq .syncs "$OUT/master.json") SYNC, not $cycles"
[ "$(jq -r .lockstep_timeouts "$OUT/master.json")" = 0 ] || die "master lock-step timeouts"
[ "$(jq -r .phase "$OUT/master.json")" = running ] || die "master ended $(jq -r .phase "$OUT/master.json")"
[ "$(jq -r .missed "$OUT/sim.json")" = 0 ] || die "the modules missed $(jq .missed "$OUT/sim.json") commands"
[ "$(jq -r .cycles "$OUT/sim.json")" = "$cycles" ] || die "the modules ran $(jq .cycles "$OUT/sim.json") cycles"
# Tracks: the same time series as in-process (x3 lives in the joints).
strip_x3() { cut -d, -f1-7,9-15,17- "$1"; }
cmp <(strip_x3 "$T/inproc/delighting_adrc.csv") <(strip_x3 "$OUT/delighting_adrc.csv") ||
  die "the installed arm's time series differs from the in-process run"
maxe=$(awk -F, 'NR > 1 && $1 >= 0.5 { for (j = 0; j < 2; ++j) { e = $(2 + 8*j) - $(3 + 8*j);
  if (e < 0) e = -e; if (e > m) m = e } } END { printf "%.3g", m }' "$OUT/delighting_adrc.csv")
awk -v m="$maxe" 'BEGIN { exit !(m < 1e-3) }' || die "max |q - q_des| = $maxe rad for t >= 0.5 s"
note "PASS: the installed packages ran the arm on vcan0: operational, $cycles cycles equal to in-process, max |e| $maxe rad, stopped cleanly"
