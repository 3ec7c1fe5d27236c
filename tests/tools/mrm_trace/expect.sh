# SPDX-License-Identifier: Apache-2.0
# Sourced by the trace tests: `expect NAME RC PATTERN -- CMD...` runs CMD,
# wants exit RC and an output line matching PATTERN (grep -E); keeps the
# output in $tmp/out; on a mismatch prints it and sets fail=1.
expect() {
  local name=$1 rc=$2 pat=$3; shift 4
  "$@" > "$tmp/out" 2>&1
  local got=$?
  if [[ $got -ne $rc ]] || ! grep -qE -- "$pat" "$tmp/out"; then
    echo "FAIL $name: exit $got (want $rc), output:"; cat "$tmp/out"; fail=1
  else
    echo "ok   $name: $(grep -E -- "$pat" "$tmp/out" | head -1)"
  fi
}
