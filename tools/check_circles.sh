#!/usr/bin/env bash
# Checks that no two source files of the project's libraries call each other, directly or round a longer
# circle: a file calls another when its object file uses a function or variable that the
# other's object file defines (nm). A circle means neither file can be read, tested or moved
# without the other (the kind of knot `commands.cc` -> `report_command.cc` -> `commands.cc`
# was). Exits 1 naming each circle's files and a symbol along each step.
#   tools/check_circles.sh [BUILD_DIR]   (default: build)
set -euo pipefail
build=${1:-build}
[ -d "$build" ] || { echo "check_circles: $build: no build directory (run tools/setup.sh)" >&2; exit 2; }
exec /usr/bin/python3 - "$build" <<'PYTHON'
import os
import subprocess
import sys

build = sys.argv[1]
# The project's libraries as the build now has them (a library of an earlier configuration may
# still lie in the build directory): their archives' members are the object files.
targets = set()
with open(os.path.join(build, "CMakeFiles", "TargetDirectories.txt")) as listing:
    for line in listing:
        name = os.path.basename(line.strip())
        if name.startswith("formation_") and name.endswith(".dir"):
            targets.add(name[:-4])
archives = {}
for directory, _, files in os.walk(build):
    for f in files:
        if f.startswith("lib") and f.endswith(".a") and f[3:-2] in targets:
            archives[f[3:-2]] = os.path.join(directory, f)
if not archives:
    sys.exit(f"check_circles: {build}: no libraries of the project (build first)")


def symbols(archive, which):
    """(member, name, kind) of every symbol `which` (--defined-only or --undefined-only)."""
    listing = subprocess.run(["nm", which, "-A", "-P", archive], capture_output=True, text=True,
                             check=True).stdout
    for line in listing.splitlines():
        where, rest = line.split(": ", 1)
        fields = rest.split()
        if len(fields) < 2:
            continue
        member = where[where.index("[") + 1:-1] if "[" in where else where
        yield member, fields[0], fields[1]


defined, used, files = {}, {}, set()
for library, archive in sorted(archives.items()):
    for member, name, kind in symbols(archive, "--defined-only"):
        files.add(f"{library}:{member[:-2]}")
        # Strong definitions only: inline functions, templates and vtables (weak, W/V/u) are
        # defined in every file that uses them and say nothing about who calls whom.
        if kind in ("T", "D", "B", "R"):
            defined.setdefault(name, set()).add(f"{library}:{member[:-2]}")
    for member, name, kind in symbols(archive, "--undefined-only"):
        used.setdefault(f"{library}:{member[:-2]}", set()).add(name)

edges = {}
for source, symbols in used.items():
    for symbol in symbols:
        for other in defined.get(symbol, ()):
            if other != source:
                edges.setdefault(source, {}).setdefault(other, symbol)

# Tarjan's strongly connected components: every component of more than one file is a circle.
index, low, on_stack, stack, components = {}, {}, set(), [], []
sys.setrecursionlimit(10000)


def visit(node):
    index[node] = low[node] = len(index)
    stack.append(node)
    on_stack.add(node)
    for other in edges.get(node, {}):
        if other not in index:
            visit(other)
            low[node] = min(low[node], low[other])
        elif other in on_stack:
            low[node] = min(low[node], index[other])
    if low[node] == index[node]:
        component = []
        while True:
            member = stack.pop()
            on_stack.discard(member)
            component.append(member)
            if member == node:
                break
        if len(component) > 1:
            components.append(sorted(component))


for node in sorted(used):
    if node not in index:
        visit(node)


def demangle(symbol):
    return subprocess.run(["c++filt", symbol], capture_output=True, text=True).stdout.strip()


for component in components:
    print(f"check_circles: these files call each other: {', '.join(component)}", file=sys.stderr)
    members = set(component)
    for source in component:
        for other, symbol in sorted(edges.get(source, {}).items()):
            if other in members:
                print(f"  {source} uses {demangle(symbol)} of {other}", file=sys.stderr)
if not components:
    print(f"check_circles: {len(files)} files, {sum(len(e) for e in edges.values())} calls "
          f"between them, no circle")
sys.exit(1 if components else 0)
PYTHON
