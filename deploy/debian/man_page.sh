#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One manual page, PROGRAM.1.gz, from the built program's --help (help2man,
# then gzip -9n). Fails, and leaves no page, when --help exits nonzero, prints
# nothing, or does not begin "PROGRAM: what it does" (the page's NAME line,
# cut before the first " (" or ". ").
# --help shows the bench file and DBC a program would read
# (arm_config/config_search.h): run it with the installed ones, so the page
# shows what the installed program shows, not the build tree. A clean
# environment and the changelog's date (SOURCE_DATE_EPOCH) make the page
# reproducible.
# Usage: man_page.sh PROGRAM_PATH VERSION CHANGELOG INCLUDE CONFIG DBC OUT.1.gz
set -euo pipefail
[ $# -eq 7 ] || { echo "usage: $0 PROGRAM_PATH VERSION CHANGELOG INCLUDE CONFIG DBC OUT.1.gz" >&2; exit 2; }
exe=$1 version=$2 changelog=$3 include=$4 config=$5 dbc=$6 out=$7
prog=$(basename "$exe")
die() { echo "man_page.sh: $prog: $*" >&2; exit 1; }
rm -f "$out"  # a failed run leaves no page of an earlier build behind
command -v help2man >/dev/null || die "help2man missing (Debian package help2man: tools/setup-deps.sh)"
command -v dpkg-parsechangelog >/dev/null || die "dpkg-parsechangelog missing (Debian package dpkg-dev)"

epoch=$(dpkg-parsechangelog -l "$changelog" -S Timestamp) || die "cannot read the date of $changelog"
run() {
  env -i PATH=/usr/bin:/bin LC_ALL=C.UTF-8 MRM_CONFIG="$config" MRM_DBC="$dbc" \
    SOURCE_DATE_EPOCH="$epoch" "$@"
}

help=$(run "$exe" --help) || die "--help exited $?"
[ -n "$help" ] || die "--help printed nothing"
first=${help%%$'\n'*}
[[ $first == "$prog: "?* ]] || die "--help does not begin '$prog: what it does': $first"
grep -q "^Usage: .*$prog" <<<"$help" || die "--help has no 'Usage: ... $prog' line"
name=${first#"$prog: "}
name=${name%%" ("*}
name=${name%%". "*}
name=${name%.}

tmp=$(mktemp)
trap 'rm -f "$tmp" "$out.tmp"' EXIT
run help2man --no-info --section=1 --version-string="$version" --name="$name" \
  --include="$include" --output="$tmp" "$exe" || die "help2man failed"
grep -q "^\.SH NAME" "$tmp" || die "help2man wrote no NAME section"
if grep -q -F -- "$(dirname "$exe")" "$tmp"; then die "the page holds the build folder $(dirname "$exe")"; fi
gzip -9n <"$tmp" >"$out.tmp"
mv "$out.tmp" "$out"
