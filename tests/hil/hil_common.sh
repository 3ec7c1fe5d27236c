# SPDX-License-Identifier: Apache-2.0
# Shared by the HIL scripts (sourced). Paths: BUILD (binaries), SRC (repo root).
set -u -o pipefail

die() { printf 'FAIL: %s\n' "$*" >&2; exit 1; }
note() { printf '%s\n' "$*"; }

# A private scratch directory, removed on exit (with every process we started).
HIL_TMP=$(mktemp -d "${TMPDIR:-/tmp}/hil.XXXXXX") || die "mktemp"
HIL_PIDS=()
hil_cleanup() {
  local rc=$? p
  for p in "${HIL_PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${HIL_PIDS[@]}"; do wait "$p" 2>/dev/null; done
  # A failure keeps its evidence (the bus run's work folder with bus.log).
  [[ -n ${HIL_KEEP:-} || $rc -ne 0 ]] && { note "kept $HIL_TMP"; return; }
  rm -rf "$HIL_TMP"
}
trap hil_cleanup EXIT
trap 'exit 130' INT TERM

# A bench config for bit-exact bus runs, derived from the shipped one:
# - the first disturbance event of each situation moves to just after the
#   metrics' 5 s settle time, so a run of a few seconds exercises a handshake /
#   tap / beating pulse train over the bus (seeds, gains, trajectories and
#   amplitudes stay the shipped ones);
# - the wall-clock guards of lock-step mode stay the bench file's own
#   (sensor_deadline_s 1.0, lockstep_timeout_s 2.0, sync_timeout_s 2.0 s).
#   In UML on a loaded host the whole VM can stall between the simulator's
#   SYNC and SENSOR frames; past a guard, mrm-joint runs the cycle on held
#   data (counted as held + late) and the run is no longer bit-exact. The
#   longest waits measured in these runs (tests/hil/bus_gaps.py on their
#   candump logs, docs/soak.md) are far inside them. HIL_GUARDS=relaxed
#   (by hand, for a host loaded beyond that) sets 4 / 8 / 10 s instead. The
#   in-process runner does not use these guards, so the comparison is fair.
# Usage: make_shifted_config OUT_DIR [BENCH] (default config/bench_2joint.yaml).
make_shifted_config() {
  local out=$1 base=${2:-$SRC/config/bench_2joint.yaml}
  mkdir -p "$out"
  sed -e "s#conditions_file: .*#conditions_file: $SRC/config/conditions.yaml#" \
      -e "s#situations_file: .*#situations_file: $out/situations.yaml#" \
      "$base" >"$out/bench.yaml"
  case ${HIL_GUARDS:-shipped} in
    shipped) ;;
    relaxed)
      sed -i -e "s#^\( *sensor_deadline_s:\) *[0-9.e-]*#\1 4.0#" \
        -e "s#^\( *sync_timeout_s:\) *[0-9.e-]*#\1 10.0#" \
        -e "s#^\( *lockstep_timeout_s:\) *[0-9.e-]*#\1 8.0#" "$out/bench.yaml"
      grep -q 'sensor_deadline_s: 4.0' "$out/bench.yaml" &&
        grep -q 'sync_timeout_s: 10.0' "$out/bench.yaml" &&
        grep -q 'lockstep_timeout_s: 8.0' "$out/bench.yaml" ||
        die "$base no longer has the keys make_shifted_config edits" ;;
    *) die "HIL_GUARDS=${HIL_GUARDS}: want shipped or relaxed" ;;
  esac
  note "guards: $(grep -oE '(sensor_deadline_s|lockstep_timeout_s|sync_timeout_s): *[0-9.e-]+' \
    "$out/bench.yaml" | tr '\n' ' ')"
  sed -e 's/{start_s: 20, end_s: 28, amplitude_nm: 0.3/{start_s: 5.2, end_s: 13.2, amplitude_nm: 0.3/' \
      -e 's/{start_s: 30, end_s: 30,/{start_s: 5.5, end_s: 5.5,/' \
      -e 's/{start_s: 20, end_s: 59.6,/{start_s: 5.2, end_s: 59.6,/' \
      "$SRC/config/situations.yaml" >"$out/situations.yaml"
  # Each edit must have hit, or config/situations.yaml changed under us.
  grep -q 'start_s: 5.2, end_s: 13.2' "$out/situations.yaml" &&
    grep -q 'start_s: 5.5, end_s: 5.5' "$out/situations.yaml" &&
    grep -q 'start_s: 5.2, end_s: 59.6' "$out/situations.yaml" ||
    die "config/situations.yaml no longer has the events this test shifts; update make_shifted_config"
}

# Metrics without the fields that legitimately differ between an in-process
# and a bus run (wall-clock figures and the bus name).
# eso_disturbance_corr needs the ESO's x3, which only the joint processes
# have: a bus run reports it as null (not measured), so it is not compared.
metrics_values() {
  jq -S 'map(del(.realtime_factor, .wall_s, .bus, .eso_disturbance_corr))' "$1"
}

# The bus run's CSV and metrics equal the in-process run's: same_as_inproc
# INPROC_DIR BUS_DIR CSV ROWS JOINTS (dies naming the first difference).
same_as_inproc() {
  local a=$1 b=$2 csv=$3 want_rows=$4 joints=$5 rows
  rows=$(($(wc -l <"$a/$csv") - 1))
  [[ $rows -eq $want_rows ]] || die "in-process CSV has $rows rows, expected $want_rows"
  [[ $(head -n 1 "$a/$csv" | tr ',' '\n' | grep -c '^q_des') -eq $joints ]] ||
    die "the CSV does not have $joints joints"
  if ! cmp "$a/$csv" "$b/$csv"; then
    diff "$a/$csv" "$b/$csv" | head -n 4
    die "$csv differs between the in-process and the bus run"
  fi
  metrics_values "$a/metrics.json" >"$HIL_TMP/m_inproc.json"
  metrics_values "$b/metrics.json" >"$HIL_TMP/m_bus.json"
  diff "$HIL_TMP/m_inproc.json" "$HIL_TMP/m_bus.json" || die "metrics values differ"
  note "CSV and metrics identical: $rows cycles, $joints joints"
}
