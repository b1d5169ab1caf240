#!/usr/bin/env bash
# Regenerates the picture of the simulator window in docs/window.md, sim/window/sim_window.png: a scripted
# walk through office_clutter (sim/window/screenshot_walk.txt), headless under Xvfb.
# Usage: scripts/screenshot.sh [build-dir]   (default: build; built if missing)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
[[ -x "$build_dir/vwc" ]] || scripts/bootstrap.sh "$build_dir"
out=sim/window/sim_window.png
xvfb-run -a -s "-screen 0 1600x900x24" "$build_dir/vwc" sim office_clutter --no-audio \
  --seconds 6 --size 1200x675 --script sim/window/screenshot_walk.txt --screenshot "$out"
size=$(stat -c %s "$out")
echo "screenshot: $out ($size bytes)"
if ((size > 150000)); then
  echo "screenshot: over 150 KB, too large to commit" >&2
  exit 1
fi
