#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Every source file, build file and script carries the project's license tag
# (LICENSE: Apache-2.0) in its first three lines.
set -uo pipefail
cd "$1" || exit 2
tag='SPDX-License-Identifier: Apache-2.0'
bad=()
while IFS= read -r f; do
  case "$f" in tests/data/*|tests/fuzz/corpus/*|tests/fuzz/regressions/*|deploy/systemd/*) continue ;; esac
  case "$f" in
    *.cc|*.h|*.py|*.sh|*.cmake|*.ld|*CMakeLists.txt) ;;
    *) head -c2 "$f" | grep -q '#!' || continue ;;
  esac
  head -n 3 "$f" | grep -qF "$tag" || bad+=("$f")
done < <(git ls-files)
if [ ${#bad[@]} -gt 0 ]; then
  printf 'no SPDX tag (%s) in:\n' "$tag"; printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "every source file carries $tag"
