#!/usr/bin/env python3
"""The hard-real-time naming convention, checked at the call sites.

Every function a hard-real-time loop may call carries the prefix `hrt_`
(docs/hard-real-time.md). This reads the loops' own functions (every function
of runtime/*.cc whose name starts with hrt_, with the lambdas inside it) and
fails on a call to anything else, apart from the few names listed below with
the reason each is allowed. So a new call in a loop either goes to an hrt_
function, whose author promised the rules (no heap, no lock, no exception, no
I/O but the CAN port), or this test names it.

  check_hrt_calls.py SOURCE_DIR        check the tree
  check_hrt_calls.py --self-test       the checker finds a bad call
"""
import pathlib
import re
import sys

# Headers whose one-line inline const accessors (`T name() const noexcept { return
# ...; }`: a member read) the loops may call without the prefix.
ACCESSOR_HEADERS = ("firmware/module/joint_module.h", "runtime/tx_buffer.h")
ACCESSOR_RE = re.compile(r"\b(\w+)\(\) const noexcept \{ return [^;{}]*; \}")
# Allowed without the prefix, and why.
ALLOWED = {
    # std::atomic's load/store: the loops' stop flag and counters (lock-free)
    "load", "store",
    # firmware/protocol/codec.h: firmware is hard-real-time by construction (no
    # heap in the MCU link: tests/mcu) and this is its constexpr id lookup
    "classify",
    # std::min / std::max on integers
    "min", "max",
}
KEYWORDS = {"if", "for", "while", "switch", "return", "sizeof", "catch", "static_assert"}

# The start of a definition or declaration of an hrt_ function (bodies() tells them apart).
DEF_START_RE = re.compile(r"^[A-Za-z_][\w:<>\s\*&]*?\b(?:\w+::)?(hrt_\w+)\s*\(", re.M)
CALL_RE = re.compile(r"(?:(\.|->)|(?<![\w.>:]))([A-Za-z_]\w*)\s*\(")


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


def check_text(path, text):
    text = strip(text)
    found, bad = 0, []
    for name, body, offset in bodies(text):
        found += 1
        for c in CALL_RE.finditer(body):
            callee = c.group(2)
            if callee.startswith("hrt_") or callee in ALLOWED or callee in KEYWORDS:
                continue
            if not c.group(1) and re.match(r"[A-Z]", callee):
                continue  # a type's constructor (e.g. RxFrame rx[...]) or a macro
            at = text.count("\n", 0, offset + c.start()) + 1
            bad.append(f"{path}:{at}: {name}() calls {callee}(), which is not hrt_ "
                       f"(rename it if it keeps the rules, or move the call out of the loop)")
    return found, bad


def self_test():
    good = "void X::hrt_run() noexcept {\n  port_->hrt_send(f);\n  if (stop->load()) {}\n}\n"
    badtxt = "void X::hrt_run() noexcept {\n  // fprintf( in a comment is fine\n  log_->write(s);\n}\n"
    n1, b1 = check_text("good.cc", good)
    n2, b2 = check_text("bad.cc", badtxt)
    ok = n1 == 1 and not b1 and n2 == 1 and len(b2) == 1 and "write()" in b2[0] and ":3:" in b2[0]
    print("self-test:", "ok" if ok else f"FAILED {n1} {b1} {n2} {b2}")
    return 0 if ok else 1


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-2].strip(), file=sys.stderr)
        return 2
    root = pathlib.Path(argv[1])
    for h in ACCESSOR_HEADERS:
        names = ACCESSOR_RE.findall((root / h).read_text())
        if not names:
            print(f"check_hrt_calls: no inline accessor found in {h}", file=sys.stderr)
            return 2
        ALLOWED.update(names)
    files = sorted((root / "runtime").glob("*.cc"))
    if not files:
        print(f"check_hrt_calls: no runtime/*.cc under {root}", file=sys.stderr)
        return 2
    total, problems = 0, []
    per_file = {}
    for f in files:
        n, bad = check_text(f.relative_to(root), f.read_text())
        per_file[f.name] = n
        total += n
        problems += bad
    # The loops must be found, or the check proves nothing.
    for need in ("realtime_loop.cc", "lockstep_driver.cc"):
        if per_file.get(need, 0) == 0:
            problems.append(f"runtime/{need}: no hrt_ function found (renamed? the check needs the loops)")
    for p in problems:
        print(p)
    print(f"check_hrt_calls: {total} hrt_ functions in runtime/ read, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
