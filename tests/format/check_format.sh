#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The C++ sources follow the repository's .clang-format (Google, 100 columns).
# Lists every file clang-format would change; fails if there is one.
set -uo pipefail
cd "$1" || exit 2
command -v clang-format >/dev/null || { echo "SKIP: clang-format not installed"; exit 77; }
bad=()
while IFS= read -r f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(git ls-files '*.cc' '*.h' 2>/dev/null || find firmware hal sim_bus tools tests -name '*.cc' -o -name '*.h')
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not formatted (run clang-format -i on them):\n'; printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "all C++ files follow .clang-format"
