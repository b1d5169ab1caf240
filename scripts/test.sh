#!/usr/bin/env bash
# Builds and runs every test (GoogleTest through CTest; the GL tests run on OSMesa, no GPU needed).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh build
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
