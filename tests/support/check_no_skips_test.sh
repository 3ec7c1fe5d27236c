#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_no_skips.py on JUnit reports written here: it passes a clean run and
# an allowed skip, and fails (exit 1, naming the test) a ctest skip, a gtest
# case skipped inside a whole-binary test, and a registered test not run;
# an allowed-list line without a reason is a usage error (exit 2).
set -u
check=$1
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
fail=0
report() {  # report FILE NAME STATUS OUTPUT
  cat >"$1" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="x" tests="1"><testcase name="$2" classname="$2" status="$3">
<system-out>$4</system-out></testcase></testsuite>
XML
}
expect() {  # expect RC WORD ARGS...
  local want=$1 word=$2
  shift 2
  python3 "$check" "$@" >"$t/out" 2>&1
  local rc=$?
  if [[ $rc != "$want" ]] || ! grep -qF -- "$word" "$t/out"; then
    echo "FAIL: check_no_skips $* -> exit $rc (want $want, mentioning '$word'):"
    cat "$t/out"
    fail=1
  fi
}
printf 'a.allowed  the reason\nbin/Suite.Ok*  another reason\n' >"$t/allowed"
report "$t/clean.xml" a.pass run "[  PASSED  ] 1 test."
report "$t/skip.xml" a.skip notrun "SKIP: something missing"
report "$t/allowed.xml" a.allowed notrun ""
report "$t/gskip.xml" bin run "[  SKIPPED ] Suite.Gone (0 ms)"
report "$t/gallowed.xml" bin run "[  SKIPPED ] Suite.Okay (0 ms)"
expect 0 "1 tests ran" --allowed "$t/allowed" "$t/clean.xml"
expect 0 "allowed skip a.allowed" --allowed "$t/allowed" "$t/allowed.xml"
expect 0 "allowed skip bin/Suite.Okay" --allowed "$t/allowed" "$t/gallowed.xml"
expect 1 "skipped: a.skip" --allowed "$t/allowed" "$t/clean.xml" "$t/skip.xml"
expect 1 "skipped: bin/Suite.Gone" --allowed "$t/allowed" "$t/gskip.xml"
printf 'a.pass\na.never\n' >"$t/registered"
expect 1 "registered but not run: a.never" --allowed "$t/allowed" --registered "$t/registered" \
  "$t/clean.xml"
printf 'a.noreason\n' >"$t/bad_allowed"
expect 2 "has no reason" --allowed "$t/bad_allowed" "$t/clean.xml"
((fail == 0)) && echo "PASS: check_no_skips refuses skips and tests not run"
exit $fail
