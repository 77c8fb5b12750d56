#!/usr/bin/python3
"""The include graph between the rooms of src/ and include/crownsph/ (a file's room: its first
folder below src/ or include/crownsph/), and the arrows that lie on a circle. Issue 45's count:
docs/architecture.md, "Rooms". usage: /usr/bin/python3 scripts/rooms.py"""
import collections
import glob
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def room(path):
    rel = os.path.relpath(path, ROOT).replace("include/crownsph/", "", 1).replace("src/", "", 1)
    return rel.split("/")[0] if "/" in rel else None  # None: the shared top (box, error)


def graph():
    edges = collections.defaultdict(set)
    files = glob.glob(os.path.join(ROOT, "src/**/*.[ch]pp"), recursive=True)
    files += glob.glob(os.path.join(ROOT, "include/crownsph/**/*.hpp"), recursive=True)
    for f in files:
        a = room(f)
        for line in open(f):
            m = re.match(r'#include "crownsph/([^"/]+)/[^"]+"', line)
            if a and m and m.group(1) != a:
                edges[a].add(m.group(1))
    return edges


def on_circle(edges, a, b):
    """Whether the arrow a -> b lies on a circle (b reaches a)."""
    seen, todo = set(), [b]
    while todo:
        x = todo.pop()
        if x == a:
            return True
        if x not in seen:
            seen.add(x)
            todo.extend(edges.get(x, ()))
    return False


def main():
    edges = graph()
    rooms = sorted(set(edges) | {b for v in edges.values() for b in v})
    for a in rooms:
        print(f"{a:12s} -> {', '.join(sorted(edges.get(a, ())))}")
    circle = [(a, b) for a in rooms for b in sorted(edges.get(a, ())) if on_circle(edges, a, b)]
    print(f"{sum(len(v) for v in edges.values())} arrows, {len(circle)} on a circle:",
          ", ".join(f"{a}->{b}" for a, b in circle) or "none")


if __name__ == "__main__":
    main()
