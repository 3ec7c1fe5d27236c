#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# reference_reader_test.sh MRM_TRACE SOURCE_DIR
# Exports traces to MCAP and validates each with @mcap/core and ajv
# (tests/npm/check_mcap.js): CRCs (summary, data section, chunks), the
# statistics, one raw message per frame line, every message valid against its
# schema, the decoded channels equal to `mrm-trace decode`. The traces: the
# golden 2-joint classic ones, a 6-joint CAN FD chain, and one with an EMCY
# fault, an unknown id and a wrong length (refused, counted, still raw); with
# --situation, the shadow firmware's channels, every message in step.
set -uo pipefail
trace=$1 src=$2
npm_dir=$src/tests/npm
if [[ ! -d $npm_dir/node_modules/@mcap/core ]]; then
  echo "FAIL: $npm_dir/node_modules lacks @mcap/core: run tools/setup-deps.sh"; exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check NAME LOG [export args...] (--situation: every shadow message in step)
  local name=$1 log=$2 in_step=; shift 2
  [[ " $* " == *" --situation "* ]] && in_step=--shadow-in-step
  if ! "$trace" export --mcap "$tmp/$name.mcap" "$log" "$@" > "$tmp/$name.export" 2>&1; then
    echo "FAIL $name: export:"; cat "$tmp/$name.export"; fail=1; return
  fi
  "$trace" decode "$log" > "$tmp/$name.decode" 2>&1
  if node "$npm_dir/check_mcap.js" "$tmp/$name.mcap" "$log" "$tmp/$name.decode" $in_step; then
    echo "ok   $name: $(cat "$tmp/$name.export")"
  else
    echo "FAIL $name"; fail=1
  fi
}
for sit in delighting sadness fusion; do
  check "$sit" "$src/tests/data/${sit}_adrc.log"
done
"$trace" synth --config "$src/config/chain_6joint.yaml" --situation delighting --duration 0.5 \
  --end sync-timeout --out "$tmp/chain6.log" || fail=1
check chain6_fd "$tmp/chain6.log"
check chain6_fd_shadow "$tmp/chain6.log" --config "$src/config/chain_6joint.yaml" --situation delighting
check delighting_shadow "$src/tests/data/delighting_adrc.log" --situation delighting
if ! grep -q ' 08[1-6]##' "$tmp/chain6.log"; then
  echo "FAIL chain6_fd: no EMCY frame in the sync-timeout trace"; fail=1
fi
{ head -n 200 "$src/tests/data/delighting_adrc.log"
  echo "(1700000000.500000) vcan0 123#DEADBEEF"
  echo "(1700000000.500010) vcan0 181#0011"; } > "$tmp/odd.log"
check odd "$tmp/odd.log" --no-dbc
if ! grep -q 'refused (unknown id): 1; refused (wrong length): 1' "$tmp/odd.export"; then
  echo "FAIL odd: the refusals are not counted:"; cat "$tmp/odd.export"; fail=1
fi
exit $fail
