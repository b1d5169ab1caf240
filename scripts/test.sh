#!/usr/bin/env bash
# Builds and runs every test (GoogleTest through CTest; the GL tests run on OSMesa, no GPU needed),
# then the evaluation's baseline check on a shortened run (the first 8 frames of every scene).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh build
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
build/vwc eval --frames 8 --baseline eval/baseline_ci.json --report build/ci_report
