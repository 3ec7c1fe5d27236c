#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The hard-real-time naming convention, checked at the call sites.

Every function a hard-real-time loop may call carries the prefix `hrt_`
(docs/hard-real-time.md). This reads every function whose name starts with
hrt_ (with the lambdas inside it) in the files of CHECKED below: the loops that
run at the period (the joint's, the master's, the simulated modules') and the
host code they call. It fails on a call to anything else, apart from the
names listed below with the reason each is allowed. So a new call in a loop
either goes to an hrt_ function, whose author promised the rules (no heap, no
lock, no exception, no I/O but the CAN port), or this test names it.

  check_hrt_calls.py SOURCE_DIR            check the tree (the files of CHECKED)
  check_hrt_calls.py SOURCE_DIR FILE...    check these files only (tests/format/fixtures)
  check_hrt_calls.py --self-test           the checker finds a bad call
"""
import pathlib
import re
import sys

# What is read: a folder means every .cc and .h in it.
CHECKED = (
    "runtime",                  # the joint's loops on a host (mrm-joint)
    "master/master_loops.cc",   # mrm-master's SYNC loops
    "master/bus_master.cc",     # the state machine they feed every frame
    "sim_bus/modules_only.cc",  # mrm-sim --modules-only's cycle loop
    "sim_bus/sim_endpoint.cc",  # the modules' bus face (sensor board, amplifier)
    "sim_bus/csv_writer.cc",    # each cycle's record into the CSV writer's ring
)
# hrt_ functions the loops call whose bodies this does not read, and what holds
# them to the rules instead:
#   firmware/                      no heap in the MCU image (tests/mcu), all noexcept
#   hal/                           the OS's CAN socket and clock: system calls are their job
#   SimulatedModules::hrt_apply    the simulated physics (plant, sensors, contact) on
#                                  fixed-size arrays: rt.SimModulesNoAlloc
#   MetricsAccumulator::hrt_add    vectors filled within reserve()'s room, never grown:
#                                  rt.SimModulesNoAlloc
# The loops themselves, each with the function that must be found in it: a
# renamed loop would otherwise drop out of the check unseen.
LOOPS = {
    "runtime/realtime_loop.cc": ("hrt_run",),
    "runtime/lockstep_driver.cc": ("hrt_run_lockstep",),
    "master/master_loops.cc": ("hrt_run_lockstep_master", "hrt_run_realtime_master"),
    "sim_bus/modules_only.cc": ("hrt_run_modules_only",),
}
# Headers whose one-line inline const noexcept accessors (`T name(args) const
# noexcept { return ...; }`: a member read) the loops may call without the prefix.
ACCESSOR_HEADERS = (
    "firmware/module/joint_module.h",
    "runtime/tx_buffer.h",
    "master/bus_master.h",
    "sim_bus/sim_endpoint.h",
    "sim_bus/simulated_modules.h",
)
ACCESSOR_RE = re.compile(r"\b(\w+)\([^()]*\) const noexcept \{ return [^;{}]*; \}")
# Firmware headers whose free functions may be called, and the member
# functions named here: firmware is hard-real-time by construction (no heap in
# the MCU image: tests/mcu; every function noexcept).
FIRMWARE_HEADERS = {
    "firmware/protocol/codec.h": (),       # the frame codec: encode_*, decode_*, classify
    "firmware/protocol/e2e.h": ("next", "check"),  # CRC; the alive counters
    "firmware/control/math.h": (),         # clip, sat, sgn
    "firmware/control/trajectory.h": ("evaluate",),  # the reference's closed form
    "firmware/util/spsc_ring.h": ("full",),  # the lock-free ring: two atomic loads
    "firmware/auth/secoc.h": (),           # freshness and tag layout of a frame
    "firmware/auth/session.h": (),         # a frame's Cycle byte (cycle_byte_of)
}
# A free function's declaration (not indented) and any noexcept function's name.
FREE_FN_RE = re.compile(r"^(?![ \t])[^\n;{}()]*?\b([a-z_]\w*)\s*\([^;{}]*\)\s*noexcept", re.M)
NOEXCEPT_FN_RE = re.compile(r"\b([a-z_]\w*)\s*\([^;{}]*\)\s*(?:const\s*)?noexcept")
# Allowed without the prefix, and why.
ALLOWED = {
    # std::atomic's load/store: the loops' stop flag and counters (lock-free)
    "load", "store",
    # std::min / std::max on integers
    "min", "max",
    # <cmath> on doubles: no heap, no lock (errno at most)
    "fabs", "round",
    # std::this_thread::yield: a wait that gives the core away (sched_yield: no
    # heap, no lock): a port's receive with a timeout, a full ring's producer
    "yield",
}
KEYWORDS = {
    "if", "for", "while", "switch", "return", "sizeof", "catch", "static_assert", "alignof",
    "decltype", "noexcept", "static_cast", "const_cast", "reinterpret_cast",
    # functional casts of fundamental types: uint8_t(x)
    "bool", "char", "int", "long", "unsigned", "float", "double", "size_t",
    "int8_t", "int16_t", "int32_t", "int64_t", "uint8_t", "uint16_t", "uint32_t", "uint64_t",
}

# The start of a definition or declaration of an hrt_ function (bodies() tells them apart).
DEF_START_RE = re.compile(r"^[ \t]*[A-Za-z_][\w:<>\s\*&]*?\b(?:\w+::)?(hrt_\w+)\s*\(", re.M)
# The heap and exceptions without a call: an hrt_ body has none of these.
FORBIDDEN_RE = re.compile(r"\b(new|delete|throw)\b")
# A call: `f(`, `a.f(`, `p->f(`, `ns::f(`, `f<T>(`; group 1 is the member access, 2 the name.
CALL_RE = re.compile(
    r"(?:(\.|->)|(?<![\w.>:]))(?:\w+::)*([A-Za-z_]\w*)\s*(?:<[^<>(){};]*>)?\s*\(")


class SetupError(Exception):
    """The tree is not what the checker needs (exit 2, not a violation's 1)."""


def strip(text):
    """Comments and string literals out, line structure kept."""
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r'"(?:\\.|[^"\\])*"', '""', text)


def bodies(text):
    """(name, body, offset of its brace) of every hrt_ function defined in text."""
    for m in DEF_START_RE.finditer(text):
        brace = text.find("{", m.end())
        semi = text.find(";", m.end())
        if brace < 0 or (0 <= semi < brace):
            continue  # a declaration
        depth, i = 0, brace
        while i < len(text):
            if text[i] == "{":
                depth += 1
            elif text[i] == "}":
                depth -= 1
                if depth == 0:
                    break
            i += 1
        yield m.group(1), text[brace:i + 1], brace


def check_text(path, text, allowed):
    """(names of the hrt_ functions found, problems) of one file's text."""
    text = strip(text)
    found, bad = [], []
    for name, body, offset in bodies(text):
        found.append(name)
        for c in CALL_RE.finditer(body):
            callee = c.group(2)
            if callee.startswith("hrt_") or callee in allowed or callee in KEYWORDS:
                continue
            if not c.group(1) and re.match(r"[A-Z]", callee):
                continue  # a type's constructor (e.g. RxFrame rx[...]) or a macro
            at = text.count("\n", 0, offset + c.start()) + 1
            bad.append(f"{path}:{at}: {name}() calls {callee}(), which is not hrt_ "
                       f"(rename it if it keeps the rules, or move the call out of the loop)")
        for k in FORBIDDEN_RE.finditer(body):
            at = text.count("\n", 0, offset + k.start()) + 1
            bad.append(f"{path}:{at}: {name}() uses `{k.group(1)}` (the heap or an exception)")
    return found, bad


def allowed_names(root):
    """ALLOWED, the accessors of ACCESSOR_HEADERS and the firmware's of FIRMWARE_HEADERS."""
    names = set(ALLOWED)

    def read(h):
        path = root / h
        if not path.is_file():
            raise SetupError(f"check_hrt_calls: {h} not found under {root}")
        return strip(path.read_text())

    for h in ACCESSOR_HEADERS:
        found = ACCESSOR_RE.findall(read(h))
        if not found:
            raise SetupError(f"check_hrt_calls: no inline accessor found in {h}")
        names.update(found)
    for h, members in FIRMWARE_HEADERS.items():
        text = read(h)
        free = FREE_FN_RE.findall(text)
        missing = set(members) - set(NOEXCEPT_FN_RE.findall(text))
        if missing or not (free or members):
            raise SetupError(f"check_hrt_calls: {h} declares no noexcept {sorted(missing) or 'function'}")
        names.update(free)
        names.update(members)
    return {n for n in names if not n.startswith("hrt_")} - KEYWORDS


def checked_files(root):
    files = []
    for entry in CHECKED:
        p = root / entry
        if p.is_dir():
            files += sorted(f for f in p.iterdir() if f.suffix in (".cc", ".h"))
        elif p.is_file():
            files.append(p)
        else:
            raise SetupError(f"check_hrt_calls: {entry} (in CHECKED) not found under {root}")
    return files


def self_test():
    good = "void X::hrt_run() noexcept {\n  port_->hrt_send(f);\n  if (stop->load()) {}\n}\n"
    badtxt = "void X::hrt_run() noexcept {\n  // fprintf( in a comment is fine\n  log_->write(s);\n}\n"
    qualified = "void hrt_wait() noexcept {\n  std::this_thread::sleep_for(d);\n}\n"
    heap = "void hrt_grow() noexcept {\n  p_ = new int[8];\n}\n"
    n1, b1 = check_text("good.cc", good, ALLOWED)
    n2, b2 = check_text("bad.cc", badtxt, ALLOWED)
    n3, b3 = check_text("qualified.cc", qualified, ALLOWED)
    n4, b4 = check_text("heap.cc", heap, ALLOWED)
    ok = (n1 == ["hrt_run"] and not b1 and n2 == ["hrt_run"] and len(b2) == 1
          and "write()" in b2[0] and ":3:" in b2[0] and len(b3) == 1 and "sleep_for()" in b3[0]
          and len(b4) == 1 and "`new`" in b4[0])
    print("self-test:", "ok" if ok else f"FAILED {n1} {b1} {n2} {b2} {n3} {b3} {n4} {b4}")
    return 0 if ok else 1


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) < 2:
        print("usage: " + "\n       ".join(__doc__.strip().splitlines()[-3:]), file=sys.stderr)
        return 2
    root = pathlib.Path(argv[1])
    tree = len(argv) == 2
    try:
        allowed = allowed_names(root)
        files = checked_files(root) if tree else [pathlib.Path(a) for a in argv[2:]]
    except SetupError as e:
        print(e, file=sys.stderr)
        return 2
    total, problems = 0, []
    for f in files:
        if not f.is_file():
            print(f"check_hrt_calls: {f} not found", file=sys.stderr)
            return 2
        shown = f.relative_to(root) if f.is_relative_to(root) else f
        found, bad = check_text(shown, f.read_text(), allowed)
        total += len(found)
        problems += bad
        for need in LOOPS.get(str(shown), ()) if tree else ():
            if need not in found:
                problems.append(f"{shown}: {need}() not found (renamed? the check needs the loop)")
    if tree:
        seen = {str(f.relative_to(root)) for f in files}
        problems += [f"{loop}: not among the files read (CHECKED)" for loop in LOOPS
                     if loop not in seen]
    for p in problems:
        print(p)
    print(f"check_hrt_calls: {total} hrt_ functions in {len(files)} files read, "
          f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
