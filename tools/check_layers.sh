#!/usr/bin/env bash
# Checks that every #include "..." under src/, render/ and python/ follows the layers written
# at the top of src/CMakeLists.txt (the lines "#   layer NAME: LAYERS IT BUILDS ON"): a file
# may include its own layer and what its layer builds on, directly or through the layers
# below. Exits 1 naming the file, the line, the include and the rule it breaks.
#   tools/check_layers.sh [REPOSITORY]   (default: this one)
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
exec /usr/bin/python3 - "$root" <<'PYTHON'
import os
import re
import sys

root = sys.argv[1]
layer_line = re.compile(r"^#\s+layer\s+(\w+):([^(]*)")
direct = {}
with open(os.path.join(root, "src", "CMakeLists.txt")) as cmake:
    for line in cmake:
        match = layer_line.match(line)
        if match:
            direct[match.group(1)] = match.group(2).split()
if not direct:
    sys.exit("check_layers: src/CMakeLists.txt states no layers (\"#   layer NAME: ...\")")
for name, below in direct.items():
    for other in below:
        if other not in direct:
            sys.exit(f"check_layers: src/CMakeLists.txt: layer {name} builds on {other}, which "
                     f"is not a layer")


def reachable(name, seen=()):
    if name in seen:
        sys.exit("check_layers: src/CMakeLists.txt: the layers form a circle: " +
                 " -> ".join(seen + (name,)))
    result = set()
    for other in direct[name]:
        result |= {other} | reachable(other, seen + (name,))
    return result


allowed = {name: reachable(name) | {name} for name in direct}


def layer_of(path):
    """The layer of a file by its path in the repository ("src/sim/x.h" -> sim)."""
    if path == "src/formation/law_api.h":
        return "sdk"  # the law SDK: standard library only, below everything
    parts = path.split("/")
    return parts[1] if parts[0] == "src" else parts[0]


def header_path(include, including):
    """Where an include's file is in the repository, or None (generated, or a system one):
    beside the including file first, as the compiler looks."""
    beside = os.path.normpath(os.path.join(os.path.dirname(including), include))
    for candidate in (beside, "src/" + include, include):
        if os.path.isfile(os.path.join(root, candidate)):
            return candidate
    return None


problems = []
include = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
for top in ("src", "render", "python"):
    for directory, _, files in os.walk(os.path.join(root, top)):
        for name in sorted(files):
            if not name.endswith((".h", ".cc")):
                continue
            path = os.path.relpath(os.path.join(directory, name), root)
            layer = layer_of(path)
            if layer not in direct:
                problems.append(f"{path}: its folder is no layer of src/CMakeLists.txt")
                continue
            with open(os.path.join(root, path), encoding="utf-8") as source:
                for number, line in enumerate(source, 1):
                    match = include.match(line)
                    if not match:
                        continue
                    target = header_path(match.group(1), path)
                    if target is None:
                        continue  # generated (build/src/generated) or not ours
                    other = layer_of(target)
                    if other not in allowed[layer]:
                        problems.append(
                            f"{path}:{number}: #include \"{match.group(1)}\": layer {layer} "
                            f"does not build on {other} (it builds on: "
                            f"{', '.join(sorted(allowed[layer] - {layer})) or 'nothing'})")
for problem in problems:
    print(f"check_layers: {problem}", file=sys.stderr)
sys.exit(1 if problems else 0)
PYTHON
