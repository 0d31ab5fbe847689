#!/usr/bin/env python3
"""Checks that no two folders of src/ include each other, directly or through others.

    tools/include_layers.py [SRC_DIR]

Reads every `#include "folder/..."` of the .hpp and .cpp files under SRC_DIR (default src/),
builds the graph folder -> folders it includes, and prints every cycle found; exits 1 if there is
one, 0 otherwise (printing the folders in an order where each includes only earlier ones).
"""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([A-Za-z0-9_]+)/')


def folder_graph(src):
    graph = {}
    for path in sorted(src.rglob("*")):
        if path.suffix not in (".hpp", ".cpp") or path.parent == src:
            continue
        folder = path.relative_to(src).parts[0]
        edges = graph.setdefault(folder, {})
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            match = INCLUDE.match(line)
            if match and match.group(1) != folder and (src / match.group(1)).is_dir():
                edges.setdefault(match.group(1), f"{path.relative_to(src.parent)}:{number}")
    return graph


def main():
    src = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "src")
    if not src.is_dir():
        print(f"error: {src}: not a folder", file=sys.stderr)
        return 2
    graph = folder_graph(src)
    order, state, cycles = [], {}, []

    def visit(folder, stack):
        state[folder] = "open"
        for other in sorted(graph.get(folder, {})):
            if state.get(other) == "open":
                loop = stack[stack.index(other):] + [other]
                where = ", ".join(f"{a} -> {b} ({graph[a][b]})" for a, b in zip(loop, loop[1:]))
                cycles.append(where)
            elif other not in state:
                visit(other, stack + [other])
        state[folder] = "done"
        order.append(folder)

    for folder in sorted(graph):
        if folder not in state:
            visit(folder, [folder])
    for cycle in cycles:
        print(f"include cycle: {cycle}")
    if cycles:
        return 1
    print("no include cycle between folders; layers from the bottom: " + " ".join(order))
    return 0


if __name__ == "__main__":
    sys.exit(main())
