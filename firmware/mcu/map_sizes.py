#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Flash and RAM of a linked image by origin, from its GNU ld map file.

  firmware/mcu/map_sizes.py IMAGE.map

Sums the input sections the link kept (after --gc-sections) per archive or
object: flash = .text/.rodata/.data initialisers/.ARM.exidx/.vectors/
.init_array, RAM = .data/.bss. The totals are arm-none-eabi-size's but for
the alignment padding between input sections; this splits them into the firmware's libraries (mrm_control,
mrm_module, mrm_protocol), the test harness and newlib/libgcc.
"""
import re
import sys
from collections import defaultdict

CONTINUED = re.compile(r"^\s+(0x[0-9a-f]+)\s+(0x[0-9a-f]+)\s+(\S.*)$")
SECTION = re.compile(r"^ (\.[\w.$]+|COMMON)(?:\s+(0x[0-9a-f]+)\s+(0x[0-9a-f]+)\s+(\S.*))?$")


def origin(path):
    m = re.search(r"lib(mrm_\w+)\.a\(", path)
    if m:
        return m.group(1)
    if "arm-none-eabi" in path or "libgcc" in path or "libc_nano" in path:
        return "newlib/libgcc"
    return "harness (" + re.sub(r".*/", "", re.sub(r"\.o$", "", path)) + ")"


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    lines = open(sys.argv[1]).read().split("\n")
    start = next((i for i, l in enumerate(lines) if l.startswith("Linker script and memory map")), None)
    if start is None:
        print(f"map_sizes: {sys.argv[1]}: not a GNU ld map file", file=sys.stderr)
        return 2
    flash, ram = defaultdict(int), defaultdict(int)
    pending, out, kept = None, "", []
    for l in lines[start:]:
        if l.startswith("/DISCARD/"):
            break
        o = re.match(r"^(\.[\w.]+)", l)
        if o:
            out = o.group(1)  # the output section the input sections below go to
            continue
        if out not in (".vectors", ".text", ".rodata", ".ARM.exidx", ".init_array", ".data", ".bss"):
            continue
        m = SECTION.match(l)
        c = CONTINUED.match(l) if pending and not m else None
        if c:
            name, (addr, size, path) = pending, c.groups()
        elif not m:
            pending = None
            continue
        else:
            name, addr, size, path = m.groups()
        if addr is None:  # long section name: the numbers are on the next line
            pending = name
            continue
        pending = None
        if size is None or not path or int(size, 16) == 0:
            continue
        kept.append((out, int(addr, 16), int(size, 16), origin(path)))
    # Merged string sections repeat the merged size at each input: an input
    # covers at most the bytes up to the next one.
    kept.sort(key=lambda k: (k[0], k[1]))
    for i, (out, addr, n, where) in enumerate(kept):
        if i + 1 < len(kept) and kept[i + 1][0] == out:
            n = min(n, kept[i + 1][1] - addr)
        if out == ".bss":
            ram[where] += n
        elif out == ".data":
            ram[where] += n
            flash[where] += n
        else:
            flash[where] += n
    for title, table in (("flash", flash), ("RAM (static; the stack is separate)", ram)):
        print(f"{title}: {sum(table.values())} bytes")
        for k, v in sorted(table.items(), key=lambda kv: -kv[1]):
            print(f"  {v:8d}  {k}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
