#!/usr/bin/env bash
# Soak (issue 13; a measurement, not a test): `vwc soak` walks the device's threaded runtime
# (core/runtime.h) with the sound through FRAMES frames of simulated time (default 18 000: an hour
# at 5 FPS), sampling the resident memory every simulated minute into build/soak.csv. Prints the
# least-squares slope of RSS over simulated time after the first WARMUP simulated seconds
# (default 300: caches, shader variants and the heap's first growth) in MB per hour, and the
# verdict: flat when it is within +-LIMIT MB per hour (default 2). Exit 1 when not flat.
# Usage: scripts/soak.sh [FRAMES] [WARMUP_S] [LIMIT_MB_PER_H]   (needs build/vwc)
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-18000}
warmup_s=${2:-300}
limit=${3:-2}
csv=build/soak.csv
build/vwc soak --frames "$frames" --sample-every 300 --csv "$csv"
awk -F, -v warmup="$warmup_s" -v limit="$limit" '
  NR > 1 && $2 >= warmup { n++; t[n] = $2; r[n] = $4; st += $2; sr += $4 }
  END {
    if (n < 2) { print "soak: fewer than 2 samples after the warm-up"; exit 1 }
    mt = st / n; mr = sr / n
    for (i = 1; i <= n; i++) { sxy += (t[i] - mt) * (r[i] - mr); sxx += (t[i] - mt) ^ 2 }
    slope = sxy / sxx * 3600
    flat = slope <= limit && slope >= -limit
    printf "soak: RSS slope %+.2f MB per simulated hour over %d samples after %d s (%.1f .. %.1f MB): %s\n",
      slope, n, warmup, r[1], r[n], flat ? "flat" : "NOT flat"
    exit flat ? 0 : 1
  }' "$csv"
