#!/usr/bin/env bash
# The main job: set up and build if needed, simulate the paper's Section IV scene on the ideal
# model, and draw its figures. Results land in runs/paper_square/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
build/formation run scenes/paper_square.yaml --out runs/paper_square --force
build/formation plot runs/paper_square
