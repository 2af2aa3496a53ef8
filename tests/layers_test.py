#!/usr/bin/env python3
"""The house's layering, checked from the sources against the build files.

sim/: each folder is one layer and one library (sim/CMakeLists.txt, saa_sim_layer
with its DEPS). A file of layer L may include "sim/F/..." only for F = L or a layer
L links, directly or through another layer; no source file sits at sim/'s root; the
layers' links have no loop, nor do the includes between sim/'s folders.

core/: each folder is one library; core/CMakeLists.txt's "user:used" pairs say which
folders a folder may include, directly or transitively. core/ never includes the
simulator (sim/), MuJoCo or OSMesa: the same SAA code runs on a real drone's images.

Every violation is printed as FILE:LINE: what, and the exit code is 1.
  tests/layers_test.py SOURCE_DIR            check the tree
  tests/layers_test.py SOURCE_DIR --planted  check that a planted upward include fails
"""
import os
import re
import shutil
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
FORBIDDEN_IN_CORE = ("mujoco/", "GL/osmesa", "GL/gl.h", "sim/")


def closure(graph):
    """Each node's set of nodes reachable through one or more edges."""
    out = {}
    for start in graph:
        seen, todo = set(), list(graph[start])
        while todo:
            n = todo.pop()
            if n not in seen:
                seen.add(n)
                todo.extend(graph.get(n, ()))
        out[start] = seen
    return out


def cycle(graph):
    """One loop of the graph as a list of nodes, or None."""
    state = {}

    def visit(n, path):
        state[n] = 1
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return path[path.index(m):] + [m]
            if m not in state:
                found = visit(m, path + [m])
                if found:
                    return found
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state:
            found = visit(n, [n])
            if found:
                return found
    return None


def sim_layers(src):
    """sim/CMakeLists.txt's layers and the layers each links."""
    text = open(os.path.join(src, "sim/CMakeLists.txt")).read()
    text = re.sub(r"#[^\n]*", "", text)
    layers = {}
    for m in re.finditer(r"saa_sim_layer\(\s*(\w+)([^)]*)\)", text):
        deps = m.group(2).split("DEPS", 1)[1].split() if "DEPS" in m.group(2) else []
        layers[m.group(1)] = set(re.findall(r"saa_sim_(\w+)", " ".join(deps)))
    return layers


def core_deps(src):
    """core/CMakeLists.txt's folders and the folders each may use."""
    text = open(os.path.join(src, "core/CMakeLists.txt")).read()
    folders = [d for d in os.listdir(os.path.join(src, "core")) if os.path.isdir(os.path.join(src, "core", d))]
    graph = {f: set() for f in folders}
    for user, used in re.findall(r'"(\w+):(\w+)"', text):
        graph.setdefault(user, set()).add(used)
    return graph


def sources(src, top):
    for dirpath, _, files in os.walk(os.path.join(src, top)):
        for f in sorted(files):
            if f.endswith((".h", ".cc")):
                yield os.path.relpath(os.path.join(dirpath, f), src)


def includes(src, rel):
    with open(os.path.join(src, rel), errors="replace") as fh:
        for n, line in enumerate(fh, 1):
            m = INCLUDE.match(line)
            if m:
                yield n, m.group(1)


def check(src):
    problems = []
    layers = sim_layers(src)
    if not layers:
        return ["sim/CMakeLists.txt: no saa_sim_layer(...) found"]
    loop = cycle(layers)
    if loop:
        problems.append("sim/CMakeLists.txt: the layers link in a loop: " + " -> ".join(loop))
    reach = closure(layers)
    folder_graph = {l: set() for l in layers}
    for rel in sources(src, "sim"):
        parts = rel.split(os.sep)
        if len(parts) == 2:
            problems.append(f"{rel}:1: a source file at sim/'s root; it belongs in one layer's folder")
            continue
        layer = parts[1]
        if layer not in layers:
            problems.append(f"{rel}:1: folder sim/{layer}/ is no layer of sim/CMakeLists.txt")
            continue
        for n, inc in includes(src, rel):
            if not inc.startswith("sim/"):
                continue
            target = inc.split("/")
            if len(target) < 3:
                problems.append(f"{rel}:{n}: includes {inc}, a file at sim/'s root")
                continue
            used = target[1]
            if used != layer:
                folder_graph[layer].add(used)
            if used != layer and used not in reach[layer]:
                below = ", ".join(sorted(reach[layer])) or "none"
                problems.append(f"{rel}:{n}: includes {inc}: layer '{layer}' may use only itself and {below}")
    loop = cycle(folder_graph)
    if loop:
        problems.append("sim/: the includes between folders run in a loop: " + " -> ".join(loop))

    graph = core_deps(src)
    reach = closure(graph)
    for rel in sources(src, "core"):
        parts = rel.split(os.sep)
        folder = parts[1] if len(parts) > 2 else ""
        for n, inc in includes(src, rel):
            if inc.startswith(FORBIDDEN_IN_CORE):
                problems.append(f"{rel}:{n}: includes {inc}: core/ never includes the simulator, MuJoCo or OSMesa")
                continue
            if not inc.startswith("core/"):
                continue
            used = inc.split("/")[1]
            if folder and used != folder and used not in reach.get(folder, set()):
                problems.append(f"{rel}:{n}: includes {inc}: core/{folder} does not link core/{used} "
                                f"(core/CMakeLists.txt's dependencies)")
    return problems


def planted(src):
    """Plants an upward include into a copy of the tree: the check must fail naming it."""
    with tempfile.TemporaryDirectory() as tmp:
        for top in ("core", "sim"):
            shutil.copytree(os.path.join(src, top), os.path.join(tmp, top))
        victim = os.path.join(tmp, "sim/base/errors.h")
        with open(victim, "a") as fh:
            fh.write('#include "sim/loop/runner.h"\n')
        core_victim = os.path.join(tmp, "core/geometry/frames.h")
        with open(core_victim, "a") as fh:
            fh.write("#include <mujoco/mujoco.h>\n")
        found = check(tmp)
    expected = ["sim/base/errors.h:", "includes sim/loop/runner.h", "core/geometry/frames.h:", "mujoco/mujoco.h"]
    text = "\n".join(found)
    missing = [e for e in expected if e not in text]
    if missing:
        print("planted includes not reported: " + ", ".join(missing))
        print(text)
        return 1
    if not any("loop" in p and "-> " in p for p in found):
        print("the planted include closes a loop (base -> loop -> ... -> base) that was not reported")
        print(text)
        return 1
    print("planted upward includes reported:\n" + text)
    return 0


def main():
    src = sys.argv[1]
    if "--planted" in sys.argv[2:]:
        return planted(src)
    problems = check(src)
    for p in problems:
        print(p)
    if problems:
        return 1
    print("layers: every include of sim/ and core/ goes down or stays in its layer")
    return 0


if __name__ == "__main__":
    sys.exit(main())
