#!/usr/bin/env bash
# The main job on the built-in scene library: renders every library scene through the simulated
# ToF sensor into out/frames/<scene>/ (the evaluation of the library replaces this once it exists).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh build
build/vwc render all --out out/frames "$@"
