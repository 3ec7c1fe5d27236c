#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# malformed_test.sh MRM_TRACE DATA_DIR
# (c) Malformed lines stop with the line number and exit 2; a truncated file
# too; unknown ids and wrong lengths are counted and listed, exit 1.
set -uo pipefail
trace=$1 data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
source "$(dirname "$0")/expect.sh"
head -n 20 "$data/delighting_adrc.log" > "$tmp/good.log"
{ head -n 6 "$tmp/good.log"; echo "(1700000000.000900) vcan0 080#0100000G"; tail -n +7 "$tmp/good.log"; } > "$tmp/badhex.log"
expect bad_hex 2 'badhex.log:7:' -- "$trace" decode "$tmp/badhex.log"
{ head -n 3 "$tmp/good.log"; echo "1700000000.000900 vcan0 080#01000000"; } > "$tmp/nots.log"
expect no_timestamp 2 'nots.log:4:' -- "$trace" decode "$tmp/nots.log"
# Truncated: the file ends in the middle of a line.
{ head -n 9 "$tmp/good.log"; printf '(1700000000.001'; } > "$tmp/trunc.log"
expect truncated 2 'trunc.log:10:' -- "$trace" decode "$tmp/trunc.log"
expect truncated_analyze 2 'trunc.log:10:' -- "$trace" analyze "$tmp/trunc.log" --situation delighting
expect truncated_resim 2 'trunc.log:10:' -- "$trace" resim "$tmp/trunc.log" --situation delighting
# Unknown id and wrong length: listed with their line numbers.
{ cat "$tmp/good.log"; echo "(1700000000.010000) vcan0 123#DEADBEEF"; echo "(1700000000.010010) vcan0 181#0011"; } > "$tmp/odd.log"
expect unknown_id 1 'unknown id +id 0x123: 1 frames, lines 21' -- "$trace" decode "$tmp/odd.log"
expect wrong_length 1 'wrong length +id 0x181: 1 frames, lines 22' -- "$trace" decode "$tmp/odd.log"
expect counted 1 'unknown id 1, wrong length 1' -- "$trace" decode "$tmp/odd.log"
# A corrupted CRC is flagged on its line.
sed '8s/#\(.*\)..$/#\1FF/' "$tmp/good.log" > "$tmp/crc.log"
if ! cmp -s "$tmp/crc.log" "$tmp/good.log"; then
  expect bad_crc 1 'bad CRC' -- "$trace" decode "$tmp/crc.log"
fi
expect clean 0 '0 frames|unknown id 0, wrong length 0' -- "$trace" decode "$tmp/good.log"
expect stdin 0 'DBC disagreements 0' -- sh -c "'$trace' decode - < '$tmp/good.log'"
expect missing_file 2 'nope.log' -- "$trace" decode "$tmp/nope.log"
exit $fail
