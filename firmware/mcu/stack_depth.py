#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Worst stack depth of the control path from GCC's -fcallgraph-info=su files.

  firmware/mcu/stack_depth.py BUILD_DIR --root REGEX ... [--indirect 'CALLER=>TARGET' ...]

Reads every *.ci file under BUILD_DIR (the mcu build writes them beside the
objects: one call graph per translation unit with each function's frame
size), and prints, for each function whose demangled name matches a --root
regex, the deepest chain of frames below it. An indirect call (a virtual
call: CanPort::send, the controller's step) in a function matching CALLER may
reach any function matching TARGET (both regexes on demangled names); the
worst of them is taken. An indirect call no rule covers fails (exit 1). A callee with no frame size
(a library function such as memcpy) counts 0 bytes and is listed; recursion
or a dynamic frame fails (exit 1): the depth would have no bound.
"""
import argparse
import pathlib
import re
import sys

NODE = re.compile(r'node: \{ title: "([^"]*)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"')
SIZE = re.compile(r'\\n(\d+) bytes \((static|dynamic|dynamic,bounded)\)')


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build_dir")
    ap.add_argument("--root", action="append", required=True)
    ap.add_argument("--indirect", action="append", default=[])
    a = ap.parse_args()
    names, frames, calls = {}, {}, {}
    files = list(pathlib.Path(a.build_dir).rglob("*.ci"))
    if not files:
        print(f"stack_depth: no .ci files under {a.build_dir} (build with -fcallgraph-info=su)",
              file=sys.stderr)
        return 2
    for f in files:
        for line in f.read_text().splitlines():
            m = NODE.search(line)
            if m:
                title, label = m.groups()
                names.setdefault(title, label.split("\\n")[0])
                s = SIZE.search(label)
                if s:
                    if s.group(2) != "static":
                        print(f"stack_depth: {names[title]}: {s.group(2)} frame", file=sys.stderr)
                        return 1
                    frames[title] = int(s.group(1))
                continue
            m = EDGE.search(line)
            if m:
                calls.setdefault(m.group(1), set()).add(m.group(2))
    rules = []
    for r in a.indirect:
        if "=>" not in r:
            print(f"stack_depth: --indirect {r}: expected CALLER=>TARGET", file=sys.stderr)
            return 2
        caller, target = r.split("=>", 1)
        rules.append((caller, [t for t, n in names.items() if re.search(target, n) and t in frames]))

    def indirect_targets(t):
        out = set()
        for caller, targets in rules:
            if re.search(caller, names.get(t, t)):
                out.update(targets)
        if not out:
            raise LookupError(f"indirect call in {names.get(t, t)}: no --indirect rule covers it")
        return sorted(out)
    memo, unsized = {}, set()

    def worst(t, stack):
        if t in memo:
            return memo[t]
        if t in stack:
            raise RecursionError(" -> ".join(names.get(x, x) for x in stack + [t]))
        if t not in frames and t != "__indirect_call":
            unsized.add(names.get(t, t))
        best, chain = 0, []
        callees = calls.get(t, set())
        for c in callees:
            for target in (indirect_targets(t) if c == "__indirect_call" else [c]):
                d, ch = worst(target, stack + [t])
                if d > best:
                    best, chain = d, ch
        memo[t] = (frames.get(t, 0) + best, [t] + chain)
        return memo[t]

    roots = [t for t, n in names.items() if any(re.search(r, n) for r in a.root) and t in frames]
    if not roots:
        print("stack_depth: no function matches the --root patterns", file=sys.stderr)
        return 2
    try:
        for t in sorted(roots, key=lambda t: names[t]):
            d, chain = worst(t, [])
            print(f"{d:6d} bytes  {names[t]}")
            print("              " + " -> ".join(f"{names.get(x, x)} ({frames.get(x, 0)})"
                                                for x in chain[1:]))
    except RecursionError as e:
        print(f"stack_depth: recursion: {e}", file=sys.stderr)
        return 1
    except LookupError as e:
        print(f"stack_depth: {e}", file=sys.stderr)
        return 1
    if unsized:
        print("callees without a frame size (library or builtin, counted 0): "
              + ", ".join(sorted(unsized)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
