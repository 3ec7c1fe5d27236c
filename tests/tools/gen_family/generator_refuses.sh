#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# generator_refuses.sh PYTHON SOURCE_DIR
# gen_family.py must refuse (exit 2, naming member and joint or key) a member
# whose gravity load is beyond the motor, an unsupported axis, an unknown key, the
# spring sensor under RK4, a friction profile or drift outside 0.5-1.6x the
# estimates, and a spring declaration outside the analysed range.
set -uo pipefail
py=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/config/family"
cp "$src/config/bench_2joint.yaml" "$src/config/conditions.yaml" "$src/config/situations.yaml" "$tmp/config/"
desc="$src/config/family/family.yaml"
fail=0
expect() {  # expect NAME PATTERN: run on $tmp/config/family/family.yaml, want exit 2 and PATTERN
  out=$("$py" "$src/tools/gen_family.py" --family "$tmp/config/family/family.yaml" \
        --out "$tmp/out" 2>&1)
  rc=$?
  if [[ $rc -ne 2 ]] || ! grep -q -- "$2" <<<"$out"; then
    echo "FAIL $1: exit $rc, output: $out"; fail=1
  else
    echo "ok   $1: $out"
  fi
}
# Seven full-size bench modules stretched out: far beyond 60 % of tau_max at joint 1.
sed -n '/^members:/q;p' "$desc" > "$tmp/config/family/family.yaml"
cat >> "$tmp/config/family/family.yaml" <<'YAML'
members:
  - name: too_heavy
    modules: [base, outer, outer, outer, outer, outer, outer]
YAML
expect gravity "members\[0\] (too_heavy): joint 1: static gravity torque .* exceeds 0.6 x tau_max"
sed -n '/^members:/q;p' "$desc" > "$tmp/config/family/family.yaml"
cat >> "$tmp/config/family/family.yaml" <<'YAML'
members:
  - name: twisted
    modules: [base, {type: outer, axis: alternating}]
YAML
expect axis "modules\[1\].axis: 'alternating' is not one of parallel, perpendicular"
sed -n '/^members:/q;p' "$desc" > "$tmp/config/family/family.yaml"
cat >> "$tmp/config/family/family.yaml" <<'YAML'
members:
  - name: typo
    modules: [base, outer]
    frictoin: high
YAML
expect unknown_key "members\[0\].frictoin: unknown key"
# The spring sensor under RK4 (it needed 100 steps a period): refused.
sed -e '/^members:/q' -e 's/^  spring: rosenbrock2$/  spring: rk4/' "$desc" > "$tmp/config/family/family.yaml"
cat >> "$tmp/config/family/family.yaml" <<'YAML'
  - name: sprung
    modules: [base, outer]
    sensor: spring
YAML
expect spring_rk4 "the spring sensor needs integrator.spring: rosenbrock2"
sed -e 's/^    scale: 1.6$/    scale: 1.7/' "$desc" > "$tmp/config/family/family.yaml"
expect friction_range "friction.x1_6.scale: 1.7: the family's true friction spans 0.5 to 1.6"
one_member() {  # one_member YAML: the description with only this member
  sed -n '/^members:/q;p' "$desc" > "$tmp/config/family/family.yaml"
  printf 'members:\n%s\n' "$1" >> "$tmp/config/family/family.yaml"
}
one_member '  - name: limp
    modules: [base, outer]
    sensor: {model: spring, stiffness_nm_per_rad: 1000.0}'
expect spring_range "members\[0\] (limp).sensor: stiffness 1000 outside the family's 2000 to 50000"
one_member '  - name: blind
    modules: [base, outer]
    sensor: {model: spring, position_sensors: none}'
expect position_sensors "(blind).sensor.position_sensors: 'none' is not one of link, motor, both"
one_member '  - name: hot
    modules: [base, outer]
    friction_drift: {scale_start: 1.0, scale_end: 2.0, ramp_s: 120.0}'
expect drift_range "(hot).friction_drift.scale_end: 2: the family's true friction spans 0.5 to 1.6"
exit $fail
