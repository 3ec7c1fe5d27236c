#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs a program over a table of bad inputs (tests/tools/<program>/bad_input.txt):
# each row must exit with its status and print its fragment (a fixed string,
# on stdout or stderr). A row:   STATUS | FRAGMENT | ARGUMENTS
# ARGUMENTS are shell words; $SRC (the source tree) and $TMP (a scratch
# folder, with a file $TMP/file and a folder $TMP/dir) are expanded, in the
# FRAGMENT too. Blank
# lines and lines starting with # are skipped. Every row runs under a 30 s
# guard: a hang is a failure, not a wait.
# Usage: bad_input_table.sh PROGRAM TABLE SRC
set -u -o pipefail
prog=$1 table=$2 SRC=$3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/bad_input.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$TMP/dir"
: >"$TMP/file"
export SRC TMP
fail=0 rows=0
while IFS= read -r line || [[ -n $line ]]; do
  [[ -z ${line// /} || $line == \#* ]] && continue
  want=$(sed 's/ *|.*//' <<<"$line")
  frag=$(cut -d'|' -f2 <<<"$line" | sed 's/^ *//; s/ *$//')
  frag=${frag//\$TMP/$TMP}
  frag=${frag//\$SRC/$SRC}
  args=$(cut -d'|' -f3- <<<"$line" | sed 's/^ *//')
  eval "set -- $args"
  out=$(timeout 30 "$prog" "$@" 2>&1)
  rc=$?
  rows=$((rows + 1))
  if [[ $rc -ne $want ]] || ! grep -qF -- "$frag" <<<"$out"; then
    printf 'FAIL %s %s: exit %d (want %d), fragment "%s" in:\n%s\n' "$(basename "$prog")" "$args" \
      "$rc" "$want" "$frag" "$out"
    fail=1
  else
    printf 'ok   %s %s -> %d: %s\n' "$(basename "$prog")" "$args" "$rc" "$(head -n 1 <<<"$out")"
  fi
done <"$table"
((rows > 0)) || { echo "FAIL: no rows in $table"; exit 1; }
# Nothing half-written is left behind by a refused run.
leftover=$(find "$TMP" -name '*.tmp' | head -n 1)
[[ -z $leftover ]] || { echo "FAIL: a refused run left $leftover"; fail=1; }
exit $fail
