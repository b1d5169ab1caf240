#!/usr/bin/env bash
# The main job on the built-in scene library: every library scene, every method (combined,
# vdisparity, ransac), scored against the ground truth into report/ (report.json, report.csv,
# report.html and its pictures), compared with the committed baseline: exit 3 on a regression.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh build
build/vwc eval --report report --baseline eval/baseline.json "$@"
