#!/usr/bin/env bash
# The main job: set up and build if needed, simulate the paper's Section IV scene on the ideal
# model, draw its figures and write its report (runs/paper_square/report.html, with the 3-D
# replay). Results land in runs/paper_square/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
build/formation run scenes/paper_square.yaml --out runs/paper_square --force
build/formation plot runs/paper_square
build/formation report runs/paper_square --open
