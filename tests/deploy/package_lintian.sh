#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian packages pass Debian's own check and are split as
# deploy/README.md says:
#   1. `cmake --build BUILD --target mrm-package` builds them (the documented
#      command: programs, manual pages, changelog, cpack);
#   2. lintian on each: no error or warning that is not overridden, every
#      override with its reason (a comment right above it), none unused;
#   3. the split: mrm-arm holds mrm-joint and mrm-master and no bench tool,
#      mrm-bench holds the bench tools, no arm program, and depends on the
#      mrm-arm of its own version (it reads mrm-arm's /etc/mrm and DBC);
#   4. every program has its manual page: not empty, its NAME line names the
#      program, no path of the build machine in it; every man: page the
#      systemd units name is in the package.
# Usage: package_lintian.sh BUILD SRC
set -euo pipefail
BUILD=$(cd "$1" && pwd) SRC=$(cd "$2" && pwd)
die() { printf 'FAIL: %s\n' "$*" >&2; exit 1; }
for c in lintian dpkg-deb; do
  command -v "$c" >/dev/null || die "$c missing (tools/setup-deps.sh)"
done
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

cmake --build "$BUILD" --target mrm-package >"$T/build.log" 2>&1 ||
  { tail -n 40 "$T/build.log"; die "cmake --build $BUILD --target mrm-package"; }
# The packages this build wrote, as cpack names them.
mapfile -t debs < <(sed -n 's/^CPack: - package: \(.*\.deb\) generated\.$/\1/p' "$T/build.log")
[ ${#debs[@]} -eq 2 ] || { cat "$T/build.log"; die "expected 2 packages, cpack wrote ${#debs[@]}"; }

declare -A programs=(
  [mrm-arm]="mrm-joint mrm-master"
  [mrm-bench]="mrm-sim mrm-lab mrm-trace mrm-loop-analysis")
seen=()
for deb in "${debs[@]}"; do
  pkg=$(dpkg-deb -f "$deb" Package)
  [ -n "${programs[$pkg]+x}" ] || die "$deb is package '$pkg', not mrm-arm or mrm-bench"
  seen+=("$pkg")
  root=$T/$pkg
  dpkg-deb -x "$deb" "$root"

  # 2. lintian: --fail-on makes an error or warning that is not overridden
  # exit 2 (not with --show-overrides, which counts the overridden ones too);
  # -I shows unused-override, an info tag.
  rc=0
  out=$(lintian -I --tag-display-limit 0 --fail-on error,warning "$deb" 2>&1) || rc=$?
  out=$(grep -v '^running with root privileges is not recommended!$' <<<"$out" || true)
  printf '%s: lintian (exit %d)\n%s\n' "$pkg" "$rc" "$out"
  [ "$rc" -eq 0 ] || die "$pkg: lintian reported an error or warning (lines above), or failed"
  if grep -E '^[EW]: ' <<<"$out"; then die "$pkg: lintian error or warning"; fi
  if grep -E 'unused-override|mismatched-override' <<<"$out"; then die "$pkg: an override lintian no longer needs"; fi
  ov=$root/usr/share/lintian/overrides/$pkg
  if [ -f "$ov" ]; then
    printf '%s: overrides (/usr/share/lintian/overrides/%s)\n' "$pkg" "$pkg"
    grep -v '^[[:space:]]*$' "$ov"
    bare=$(awk '/^[[:space:]]*$/ { prev = ""; next }
                /^#/ { prev = "#"; next }
                prev != "#" { print FILENAME ":" NR ": " $0 } { prev = "" }' "$ov")
    [ -z "$bare" ] || die "$pkg: an override without its reason in a comment right above it: $bare"
  fi

  # 3. The split.
  for p in "${!programs[@]}"; do
    for prog in ${programs[$p]}; do
      if [ "$p" = "$pkg" ]; then
        [ -x "$root/usr/bin/$prog" ] || die "$pkg has no /usr/bin/$prog"
      else
        [ ! -e "$root/usr/bin/$prog" ] || die "$pkg holds /usr/bin/$prog, which is $p's"
      fi
    done
  done
  n=$(find "$root/usr/bin" -type f | wc -l)
  [ "$n" -eq "$(wc -w <<<"${programs[$pkg]}")" ] ||
    die "$pkg holds $n programs, not the ${programs[$pkg]} listed here"
  version=$(dpkg-deb -f "$deb" Version)
  if [ "$pkg" = mrm-bench ]; then
    dpkg-deb -f "$deb" Depends | grep -qF "mrm-arm (= $version)" ||
      die "mrm-bench does not depend on mrm-arm (= $version): $(dpkg-deb -f "$deb" Depends)"
  fi

  # 4. The manual pages.
  for prog in ${programs[$pkg]}; do
    page=$root/usr/share/man/man1/$prog.1.gz
    [ -f "$page" ] || die "$pkg has no manual page for $prog (usr/share/man/man1/$prog.1.gz)"
    text=$(zcat "$page") || die "$page is no gzip file"
    [ -n "$text" ] || die "$prog.1.gz is empty"
    name=$(sed -n '/^\.SH NAME$/{n;p;q}' <<<"$text")
    [[ $name == "$prog \\- "?* ]] || die "$prog.1.gz: the NAME line is '$name', not '$prog \\- ...'"
    grep -q "^\.SH OPTIONS" <<<"$text" || die "$prog.1.gz has no OPTIONS section"
    if grep -F -e "$SRC" -e "$BUILD" <<<"$text"; then die "$prog.1.gz holds a path of the build machine"; fi
  done
  # The units' Documentation=man:PAGE(1) are pages of this package.
  for ref in $(cat "$root"/usr/lib/systemd/system/* 2>/dev/null | grep -o 'man:[a-z0-9@.-]*([0-9])' || true); do
    page=${ref#man:}
    page=$root/usr/share/man/man${page: -2:1}/${page%(*}.${page: -2:1}.gz
    [ -f "$page" ] || die "$pkg: a unit names $ref, not in the package (${page#"$root"})"
  done
  echo "$pkg $version: lintian clean, programs ${programs[$pkg]}, each with its manual page"
done
[ "$(printf '%s\n' "${seen[@]}" | sort -u | wc -l)" -eq 2 ] || die "packages built: ${seen[*]}"
echo "PASS: mrm-arm and mrm-bench built, lintian clean (overrides with reasons), split, manual pages"
