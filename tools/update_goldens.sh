#!/usr/bin/env bash
# Rewrites tests/golden/hashes.txt from the current build: run it when a change of results is
# intended, then commit the file with the reason.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh >/dev/null
FORMATION_UPDATE_GOLDENS=1 build/tests/golden_test  # also rewrites tests/golden/*.png
git --no-pager diff --stat tests/golden/ || true
