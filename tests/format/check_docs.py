#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The documents' own rules, checked.

  check_docs.py links SOURCE_DIR        every relative link of the tracked Markdown files
                                        points at a file that exists (and, with #anchor,
                                        at a heading of that file)
  check_docs.py front-door SOURCE_DIR   README.md: at most 250 lines, no dated line; no
                                        tracked file outside CHANGELOG.md names a numbered
                                        issue (say what it refers to instead)
  check_docs.py --self-test             the checks find what they are for
"""
import os
import pathlib
import re
import subprocess
import sys
import tempfile

README_MAX_LINES = 250
DATE_RE = re.compile(r"\b20[0-9]{2}-[0-9]{2}-[0-9]{2}\b")
ISSUE_RE = re.compile(r"\bissue [0-9]+", re.I)
# Inline links and images: [text](target) or [text](target "title").
LINK_RE = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
FENCE_RE = re.compile(r"^\s*(```|~~~)")
CODE_SPAN_RE = re.compile(r"(`+)(?:(?!\1).)+?\1")


def tracked_files(root):
    """The files git tracks under root, or (no git) every file but builds and hidden ones."""
    try:
        out = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], check=True,
                             capture_output=True).stdout.decode()
        files = [f for f in out.split("\0") if f]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for d, dirs, names in os.walk(root):
        dirs[:] = [x for x in dirs if not x.startswith((".", "build"))]
        files += [os.path.relpath(os.path.join(d, n), root) for n in names]
    return files


def prose_lines(text):
    """(line number, line) outside fenced code blocks, with inline code spans blanked."""
    fenced = False
    for n, line in enumerate(text.split("\n"), 1):
        if FENCE_RE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            yield n, CODE_SPAN_RE.sub(lambda m: m.group(0).replace("](", "] ("), line)


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`([^`]*)`", r"\1", heading.strip().lower())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path):
    seen, out = {}, set()
    for _, line in prose_lines(path.read_text(encoding="utf-8")):
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        s = slug(m.group(1))
        k = seen.get(s, 0)
        seen[s] = k + 1
        out.add(s if k == 0 else f"{s}-{k}")
    return out


def check_links(root):
    root = pathlib.Path(root)
    bad, count = [], 0
    for rel in tracked_files(root):
        if not rel.endswith(".md"):
            continue
        md = root / rel
        if not md.is_file():
            continue
        for n, line in prose_lines(md.read_text(encoding="utf-8")):
            for m in LINK_RE.finditer(line):
                target = m.group(1)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):
                    continue  # http:, https:, mailto:, file:
                count += 1
                path, _, anchor = target.partition("#")
                dest = (md.parent / path).resolve() if path else md
                if not dest.exists():
                    bad.append(f"{rel}:{n}: link to {target}: {path} does not exist")
                elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                    bad.append(f"{rel}:{n}: link to {target}: no heading '#{anchor}' in "
                               f"{os.path.relpath(dest, root)}")
    return count, bad


def check_front_door(root):
    root = pathlib.Path(root)
    bad = []
    readme = root / "README.md"
    lines = readme.read_text(encoding="utf-8").split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if len(lines) > README_MAX_LINES:
        bad.append(f"README.md: {len(lines)} lines, more than {README_MAX_LINES} (move the "
                   f"detail to docs/)")
    for n, line in enumerate(lines, 1):
        if DATE_RE.search(line):
            bad.append(f"README.md:{n}: a dated line (dates belong to the docs/ page that "
                       f"holds the measurement): {line.strip()}")
    for rel in tracked_files(root):
        if rel == "CHANGELOG.md":
            continue
        try:
            text = (root / rel).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            continue  # binary, or gone from the work tree
        for n, line in enumerate(text.split("\n"), 1):
            m = ISSUE_RE.search(line)
            if m:
                bad.append(f"{rel}:{n}: '{m.group(0)}': name what it refers to (the history "
                           f"is in CHANGELOG.md and git)")
    return bad


def self_test():
    """Each check fails on a tree made to break it, and passes on a clean one."""
    failures = []
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        (root / "docs").mkdir()
        (root / "docs" / "page.md").write_text("# A page\n\n## The master's SYNC\n\nBack: "
                                               "[home](../README.md).\n")
        readme = ("# Front\n\n[page](docs/page.md), [part](docs/page.md#the-masters-sync), "
                  "[top](#front), [web](https://example.org/x)\n\n```\n[not a link](nowhere)\n"
                  "```\n`[code](nowhere)`\n")
        (root / "README.md").write_text(readme)
        n, bad = check_links(root)
        if bad or n != 4:
            failures.append(f"clean tree: links {n} (expected 4), {bad}")
        if check_front_door(root):
            failures.append(f"clean tree: front door {check_front_door(root)}")

        (root / "README.md").write_text(readme + "[gone](docs/gone.md) [bad anchor]"
                                        "(docs/page.md#nowhere)\n")
        _, bad = check_links(root)
        if len(bad) != 2:
            failures.append(f"broken link and anchor: expected 2 findings, got {bad}")

        (root / "README.md").write_text(readme + "Measured 2026-12-20.\n")
        if len(check_front_door(root)) != 1:
            failures.append("a dated README line was not found")
        (root / "README.md").write_text(readme + "x\n" * README_MAX_LINES)
        if len(check_front_door(root)) != 1:
            failures.append("a README over the limit was not found")
        (root / "README.md").write_text(readme)
        numbered = "see iss" + "ue 12 for why\n"
        (root / "docs" / "page.md").write_text(numbered)
        (root / "CHANGELOG.md").write_text(numbered)
        found = check_front_door(root)
        if len(found) != 1 or not found[0].startswith("docs/page.md:1:"):
            failures.append(f"a numbered issue outside CHANGELOG.md: expected one finding in "
                            f"docs/page.md, got {found}")
    for f in failures:
        print("self-test FAILED:", f)
    if not failures:
        print("self-test: every check finds what it is for")
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 3 or argv[1] not in ("links", "front-door"):
        print(__doc__, file=sys.stderr)
        return 2
    root = pathlib.Path(argv[2])
    if not (root / "README.md").is_file():
        print(f"check_docs.py: {root}: no README.md (not the source tree?)", file=sys.stderr)
        return 2
    if argv[1] == "links":
        count, bad = check_links(root)
        for b in bad:
            print(b)
        print(f"{count} relative links checked, {len(bad)} broken")
        return 1 if bad else 0
    bad = check_front_door(root)
    for b in bad:
        print(b)
    print("README.md is a front door; no numbered issue outside CHANGELOG.md" if not bad
          else f"{len(bad)} findings")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
