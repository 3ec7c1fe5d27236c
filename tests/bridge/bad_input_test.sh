#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# bad_input_test.sh BUILD SRC
# mrm-bridge on bad input: a --replay file that is no candump log, a truncated
# one, an empty one, an unknown situation, a port in use: exit 2 with a
# message naming what and where; and (no CAN in this kernel, or no bus named)
# a bus it cannot open: exit 2, never a half-started server.
set -uo pipefail
BUILD=$1 SRC=$2
tmp=$(mktemp -d)
trap 'kill "${holder:-0}" 2>/dev/null; rm -rf "$tmp"' EXIT
fail=0
source "$SRC/tests/tools/mrm_trace/expect.sh"
cfg=$SRC/config/chain_6joint.yaml
bridge=("$BUILD/mrm-bridge" --config "$cfg" --port 0 --duration 1)
cp "$cfg" "$tmp/arm.yaml"
expect not_candump 2 'arm.yaml:[0-9]+: expected' -- "${bridge[@]}" --replay "$tmp/arm.yaml"
"$BUILD/mrm-trace" synth --config "$cfg" --situation delighting --duration 0.05 --out "$tmp/ok.log" >/dev/null
{ head -n 40 "$tmp/ok.log"; printf '(1700000000.05'; } >"$tmp/trunc.log"
expect truncated 2 'trunc.log:41: ' -- "${bridge[@]}" --replay "$tmp/trunc.log"
: >"$tmp/empty.log"
expect empty 2 'empty.log: no CAN frames' -- "${bridge[@]}" --replay "$tmp/empty.log"
expect situation 2 'situation nope: not a situation' -- "${bridge[@]}" --replay "$tmp/ok.log" --situation nope
python3 -c 'import socket, sys, time
s = socket.socket(); s.bind(("0.0.0.0", 0)); s.listen(); print(s.getsockname()[1], flush=True); time.sleep(30)' \
  >"$tmp/port" &
holder=$!
for _ in $(seq 50); do [[ -s $tmp/port ]] && break; sleep 0.1; done
expect port_in_use 2 "cannot listen on \*:$(cat "$tmp/port") \(port in use" -- \
  "$BUILD/mrm-bridge" --config "$cfg" --replay "$tmp/ok.log" --port "$(cat "$tmp/port")"
expect no_bus 2 'mrm-bridge: .*(CAN|can)' -- "${bridge[@]}" --can nosuchcan0
# A good replay with nobody subscribing still serves and stops cleanly.
expect idle_replay 0 'mrm-bridge: 0 frames, 0 decoded' -- \
  "${bridge[@]}" --replay "$tmp/ok.log"
exit $fail
