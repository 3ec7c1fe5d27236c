#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The tree is the architecture, checked on the build's own graph.

Configures the source tree into a scratch folder with `cmake --graphviz`,
maps every target to the folder that declares it, and fails when
  - a library's folder is not named after it (mrm_<folder>),
  - a target links a program (an executable),
  - the folders' dependency graph has a cycle,
  - a file includes a header of a folder its own folder does not link,
  - a folder of the README's map does not exist, or a top-level folder of
    the tree is missing from the map.
usage: folder_graph.py SOURCE_DIR SCRATCH_DIR
"""
import pathlib
import re
import subprocess
import sys

# Libraries whose folder holds more than one, or that serve tests only.
NAMED_OTHERWISE = {"mrm_mcu_replay": "firmware/mcu", "mrm_mcu_runtime": "firmware/mcu"}
NOT_IN_MAP = {"config", "deploy", "docs", "tests"}


def declared_targets(src):
    """target -> (folder, kind) from every CMakeLists.txt's add_library/add_executable."""
    out = {}
    for cm in src.rglob("CMakeLists.txt"):
        rel = cm.parent.relative_to(src).as_posix()
        if rel.startswith("build") or "/_deps/" in rel:
            continue
        text = cm.read_text()
        for kind, name in re.findall(r"add_(library|executable)\(\s*([A-Za-z0-9_.\-]+)", text):
            if name.startswith("${"):
                continue
            out[name] = (rel, kind)
    return out


def graph_edges(dot):
    names, edges = {}, []
    for node, label in re.findall(r'"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"', dot):
        names[node] = label
    # (from, to, styled): dotted is a private link, dashed an interface one,
    # solid a public link or, into a program, an add_dependencies build order.
    for a, b, style in re.findall(r'"(node\d+)"\s*->\s*"(node\d+)"\s*(\[ style = \w+ \])?', dot):
        if a != b:
            edges.append((names.get(a), names.get(b), bool(style)))
    return edges


def find_cycle(graph):
    state, stack = {}, []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if not state.get(m):
                c = visit(m)
                if c:
                    return c
        state[n] = 2
        stack.pop()
        return None

    for n in sorted(graph):
        if not state.get(n):
            c = visit(n)
            if c:
                return c
    return None


def reachable(graph, start):
    seen, todo = set(), [start]
    while todo:
        n = todo.pop()
        for m in graph.get(n, ()):
            if m not in seen:
                seen.add(m)
                todo.append(m)
    return seen


def include_arrows(src, targets, folders):
    """An #include of another folder's header needs a link to that folder."""
    with_target = {f for f, _ in targets.values()}
    problems = []
    for path in sorted(src.rglob("*")):
        rel = path.relative_to(src).as_posix()
        if path.suffix not in (".cc", ".h") or rel.startswith(("tests/", "build")):
            continue
        own = rel.rsplit("/", 1)[0]
        if own not in with_target:
            continue  # header-only folders (firmware/ports, firmware/util)
        allowed = reachable(folders, own) | {own}
        for inc in re.findall(r'^#include "([^"]+)"', path.read_text(), re.M):
            folder = inc.rsplit("/", 1)[0] if "/" in inc else own
            if folder in with_target and folder not in allowed:
                problems.append(f"{rel} includes {inc}, but {own}/ does not link {folder}/")
    return problems


def readme_map(src):
    text = (src / "README.md").read_text()
    m = re.search(r"## What is where.*?```\n(.*?)```", text, re.S)
    if not m:
        return None
    top, sub = set(), set()
    for line in m.group(1).splitlines():
        # A folder starts a line or a second column (after two spaces).
        names = re.findall(r"(?:^|\s{2})([a-z_]+)/(?=\s|$)", line)
        if re.match(r"^[a-z_]+/", line):
            top.update(names)
        elif re.match(r"^  [a-z_]+/", line):
            sub.update(re.findall(r"(?:^|\s)([a-z_]+)/(?=\s|$)", line))
    return top, sub


def main():
    src, scratch = pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2])
    scratch.mkdir(parents=True, exist_ok=True)
    dot_file = scratch / "graph.dot"
    subprocess.run(["cmake", "-S", str(src), "-B", str(scratch / "build"),
                    f"--graphviz={dot_file}"], check=True, stdout=subprocess.DEVNULL)
    targets = declared_targets(src)
    problems = []
    for name, (folder, kind) in sorted(targets.items()):
        if kind != "library" or folder.startswith("tests"):
            continue
        want = NAMED_OTHERWISE.get(name)
        if want is not None:
            if folder != want:
                problems.append(f"{name} is declared in {folder}, not {want}")
        elif name != "mrm_" + pathlib.PurePosixPath(folder).name:
            problems.append(f"library {name} lives in {folder}/: not named after its folder")
    folders = {}
    edges = graph_edges(dot_file.read_text())
    for a, b, styled in edges:
        if a not in targets or b not in targets:
            continue  # imported targets (Eigen3::Eigen, GTest, ...)
        fa, fb = targets[a][0], targets[b][0]
        if targets[b][1] == "executable":
            if styled:
                problems.append(f"{a} ({fa}) links the program {b}")
            continue  # built first (a test or tool runs it), not linked
        if fa != fb:
            folders.setdefault(fa, set()).add(fb)
    problems += include_arrows(src, targets, folders)
    cycle = find_cycle(folders)
    if cycle:
        problems.append("folder cycle: " + " -> ".join(cycle))
    mapped = readme_map(src)
    if mapped is None:
        problems.append("README.md has no folder map (## What is where, a ``` block)")
    else:
        top, sub = mapped
        tracked = subprocess.run(["git", "-C", str(src), "ls-files"], capture_output=True,
                                 text=True, check=True).stdout.split()
        tree_top = {p.split("/")[0] for p in tracked if "/" in p and not p.startswith(".")}
        for d in sorted(top - tree_top):
            problems.append(f"README's map names {d}/, which is not in the tree")
        for d in sorted(tree_top - top - NOT_IN_MAP):
            problems.append(f"{d}/ is in the tree but not in README's map")
        fw = {p.split("/")[1] for p in tracked if p.startswith("firmware/") and p.count("/") >= 2}
        for d in sorted(sub - fw):
            problems.append(f"README's map names firmware/{d}/, which is not in the tree")
        for d in sorted(fw - sub):
            problems.append(f"firmware/{d}/ is not in README's map")
    n_edges = sum(len(v) for v in folders.values())
    print(f"{len(targets)} targets in {len({f for f, _ in targets.values()})} folders; "
          f"{n_edges} folder-to-folder arrows")
    for p in problems:
        print("FAIL:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
