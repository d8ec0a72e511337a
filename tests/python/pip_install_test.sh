#!/usr/bin/env bash
# `pip install .` as the README gives it, offline: a venv over Debian's site packages (NumPy,
# pandas), the package built by setup.py with the project's CMake in a build directory of its
# own, then a run from outside the source tree. Run by CTest.
#   pip_install_test.sh SOURCE_DIR PYTHON
set -euo pipefail
source_dir=$1
python=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" -m venv --system-site-packages "$work/venv"
FORMATION_BUILD_DIR="$work/build" "$work/venv/bin/python" -m pip install -q --no-build-isolation \
  --no-index "$source_dir" >"$work/pip.log" 2>&1 || { cat "$work/pip.log"; exit 1; }
cd "$work"
"$work/venv/bin/python" - "$source_dir" <<'PY'
import sys, formation
assert formation.__file__.startswith(sys.prefix), formation.__file__
run = formation.run(sys.argv[1] + "/scenes/paper_square_limited.yaml")
assert run.status == "ok" and len(run.trajectory) == 24004, run
print("installed", formation.__file__, run)
PY
