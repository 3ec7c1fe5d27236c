#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Fails a test run that skipped a test or left one out (tools/run-tests.sh).

ctest exits 0 when a test skips (SKIP_RETURN_CODE, a gtest GTEST_SKIP), so CI
could not tell "passed" from "not run". This reads ctest's JUnit reports
(--output-junit) and fails, naming each, on
  - a ctest test reported skipped or not run, and
  - a gtest case skipped inside a test that runs a whole gtest binary (the
    "[  SKIPPED ] Suite.Case" lines of its output; needs the full output:
    ctest --test-output-size-passed),
unless it matches a line of the allowed list (tests/allowed_skips.txt: a
pattern, then the reason). With --registered FILE (the names `ctest -N`
lists), every registered test must appear in some report: one that no run
selected is an error too.

Usage: check_no_skips.py --allowed FILE [--registered FILE] REPORT.xml...
Exit 0 clean, 1 a skip or a test not run, 2 usage or an unreadable file.
"""
import argparse
import fnmatch
import re
import sys
import xml.etree.ElementTree as ET

GTEST_SKIPPED = re.compile(r"^\[  SKIPPED \] (\S+) \(\d+ ms\)$", re.M)


def read_allowed(path):
    """[(pattern, reason)]: one per line, `pattern  reason...`; # comments."""
    allowed = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.split(None, 1)
            if len(parts) < 2 or not parts[1].strip():
                raise ValueError(f"{path}:{n}: '{parts[0]}' has no reason")
            allowed.append((parts[0], parts[1].strip()))
    return allowed


def skips_in(report):
    """(ran, skipped): the test names a JUnit report holds and what skipped."""
    ran, skipped = set(), []
    for case in ET.parse(report).getroot().iter("testcase"):
        name = case.get("name")
        ran.add(name)
        status = case.get("status", "run")
        if status not in ("run", "fail") or case.find("skipped") is not None:
            skipped.append(name)
            continue
        out = case.find("system-out")
        text = (out.text or "") if out is not None else ""
        for sub in GTEST_SKIPPED.findall(text):
            skipped.append(f"{name}/{sub}")
    return ran, skipped


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--allowed", required=True)
    ap.add_argument("--registered")
    ap.add_argument("reports", nargs="+")
    a = ap.parse_args()
    try:
        allowed = read_allowed(a.allowed)
        ran, skipped = set(), []
        for r in a.reports:
            got, s = skips_in(r)
            ran |= got
            skipped += s
        registered = None
        if a.registered:
            with open(a.registered, encoding="utf-8") as f:
                registered = [ln.strip() for ln in f if ln.strip()]
    except (OSError, ValueError, ET.ParseError) as e:
        print(f"check_no_skips: {e}", file=sys.stderr)
        return 2
    bad = []
    for name in skipped:
        why = next((r for p, r in allowed if fnmatch.fnmatchcase(name, p)), None)
        if why is None:
            bad.append(f"skipped: {name}")
        else:
            print(f"check_no_skips: allowed skip {name}: {why}")
    for name in registered or []:
        if name not in ran:
            bad.append(f"registered but not run: {name}")
    for b in bad:
        print(f"check_no_skips: {b} (not on {a.allowed})", file=sys.stderr)
    if bad:
        print(f"check_no_skips: {len(bad)} test(s) not run; a skip needs a line with its "
              f"reason in {a.allowed}", file=sys.stderr)
        return 1
    print(f"check_no_skips: {len(ran)} tests ran, no skip outside {a.allowed}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
