#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the module family's bench files from its one description.

    python3 tools/gen_family.py [--family config/family/family.yaml] [--out DIR] [--check]

Reads config/family/family.yaml (module types, friction profiles, members)
and its template bench (config/bench_2joint.yaml), and writes one complete
bench file per member, <name>.yaml, next to the description (or into --out).
--check writes into a temporary folder and fails (exit 1) if any committed
file differs, is missing, or is a stale generated file no member produces.

Python with Debian's python3-yaml rather than a C++ tool: it is a data
transformation run by hand when the family changes, not on any path that
runs the controller, and the repository's other generator (dbc) is
Python too. The bench files it writes are what config_loader validates.

A member is refused (exit 2, naming the member and the joint) if it is not
physically feasible: the static gravity torque at a motor with the arm
stretched horizontally (the largest any configuration can need) above
gravity_limit_frac of tau_max; or an RK4 step too long for the friction's
stiction zone.
"""
import argparse
import difflib
import os
import sys
import tempfile

from family.description import FamilyError
from family.members import generate
from family.render import generated_files


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.normpath(os.path.join(here, "..", "config", "family", "family.yaml"))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[2:]))
    ap.add_argument("--family", default=default, help="the description (default: %(default)s)")
    ap.add_argument("--out", help="where to write (default: the description's folder)")
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temporary folder; exit 1 if the committed files differ")
    a = ap.parse_args()
    try:
        files = generate(a.family)
    except FamilyError as e:
        print(f"gen_family: {e}", file=sys.stderr)
        return 2
    folder = a.out or os.path.dirname(os.path.abspath(a.family))
    if a.check:
        bad = []
        with tempfile.TemporaryDirectory() as tmp:
            for f, text in files.items():
                with open(os.path.join(tmp, f), "w", encoding="utf-8") as h:
                    h.write(text)
            for f, text in files.items():
                path = os.path.join(folder, f)
                if not os.path.exists(path):
                    bad.append(f"{path}: missing")
                    continue
                with open(path, encoding="utf-8") as h:
                    old = h.read()
                if old != text:
                    diff = difflib.unified_diff(old.splitlines(), text.splitlines(), path,
                                                os.path.join(tmp, f), lineterm="", n=1)
                    bad.append(f"{path}: differs from a fresh generation:\n" + "\n".join(diff))
            for f in generated_files(folder):
                if f not in files:
                    bad.append(f"{os.path.join(folder, f)}: generated, but no member makes it")
        if bad:
            print("\n".join(bad), file=sys.stderr)
            print("gen_family: not up to date: run python3 tools/gen_family.py",
                  file=sys.stderr)
            return 1
        print(f"gen_family: {len(files)} bench files up to date in {folder}")
        return 0
    os.makedirs(folder, exist_ok=True)
    for f in generated_files(folder):  # a removed member's file goes too
        if f not in files:
            os.remove(os.path.join(folder, f))
    for f, text in files.items():
        with open(os.path.join(folder, f), "w", encoding="utf-8") as h:
            h.write(text)
    print(f"gen_family: wrote {len(files)} bench files to {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
