#!/usr/bin/env bash
# Regenerates both committed regression baselines with the release build (issue 24): the main
# job's eval/baseline.json (every library scene, whole, every method, the real recordings) and the
# test command's eval/baseline_ci.json (the same on the first 8 frames of every scene), each with
# the speed ratios measured in the same run (eval/bench.h); the main one also carries the
# sensitivity report (--ablate-sensor: the sweep once more per sensor effect, a few minutes).
# Review the diff before committing:
# a baseline moves only with a change that explains it. Usage: scripts/write_baselines.sh
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh build
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
build/vwc eval --real --ablate-sensor --report "$tmp/full" --write-baseline eval/baseline.json
build/vwc eval --real --frames 8 --report "$tmp/ci" --write-baseline eval/baseline_ci.json
