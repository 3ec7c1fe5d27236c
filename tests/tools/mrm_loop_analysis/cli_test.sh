#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# mrm-loop-analysis on bad input and on gains the config loader refuses: it
# must load those (showing where they fail is its purpose) and --check exits 1;
# a bad --set or an unwritable --out exits 2 naming the flag, writing nothing.
set -uo pipefail
tool=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() {  # expect NAME RC PATTERN ARGS...
  local name=$1 want=$2 pat=$3; shift 3
  out=$("$tool" "$@" 2>&1); rc=$?
  if [[ $rc -ne $want ]] || ! grep -qE -- "$pat" <<<"$out"; then
    echo "FAIL $name: exit $rc (want $want), pattern '$pat' in:"; echo "$out"; fail=1
  else echo "ok   $name"; fi
}
sed "s/torque_fb_direct_share: 0.7/torque_fb_direct_share: 1.0/" "$src/config/conditions.yaml" >"$tmp/c.yaml"
sed "s|conditions_file: conditions.yaml|conditions_file: $tmp/c.yaml|; s|situations_file: situations.yaml|situations_file: $src/config/situations.yaml|" \
  "$src/config/bench_2joint.yaml" >"$tmp/b.yaml"
expect shipped_keeps 0 "keeps the margins" --check --config "$src/config/bench_2joint.yaml"
expect refused_gains_load 1 "VIOLATES the margins" --check --config "$tmp/b.yaml" --condition one --joint 1
expect bad_set_key 2 "--set nope=1: expected KEY=VALUE" --set nope=1
expect bad_set_value 2 "--set eso_omega0_rad_s=abc" --set eso_omega0_rad_s=abc
expect set_out_of_range 2 "--set eso_omega0_rad_s=1e9" --set eso_omega0_rad_s=1e9
expect bad_joint 2 "--joint 9: .* has joints 1..2" --joint 9
expect bad_out 2 "--out: '$tmp/no/x.dat' cannot be written" --table --out "$tmp/no/x.dat"
expect table_written 0 "M/Jm" --condition one --joint 1 --table --out "$tmp/t.dat"
[[ -s "$tmp/t.dat" && ! -e "$tmp/t.dat.tmp" ]] && echo "ok   table_file" || { echo "FAIL table_file"; fail=1; }
exit $fail
