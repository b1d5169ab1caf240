#!/usr/bin/env bash
# The main job on the built-in scene library: every library scene, every method (combined,
# vdisparity, ransac, adaptive), scored against the ground truth into report/ (report.json,
# report.csv, report.html and its pictures), and on the real recordings of eval/real/ (--real:
# real.csv and the report's "real" section), compared with the committed baseline: exit 3 on a
# regression.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh build
build/vwc eval --real --report report --baseline eval/baseline.json "$@"
