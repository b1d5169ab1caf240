#!/usr/bin/env bash
# Builds and runs every test: the evaluation's baseline check on a shortened run (the first 8
# frames of every scene, and the real recordings of eval/real/; exit 3 on a regression), then
# GoogleTest through CTest (the GL and audio tests run on OSMesa and OpenAL's loopback device, no
# GPU or sound card needed), then the readers of untrusted input under ASan + UBSan and each of
# their libFuzzer targets for 20 s (scripts/fuzz.sh; clang is required, not optional).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh build
baseline=0
rm -rf build/ci_report  # a report of a vwc before issue 13 lacks the .vwc-output marker
build/vwc eval --real --frames 8 --baseline eval/baseline_ci.json --report build/ci_report || baseline=$?
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
scripts/fuzz.sh 20
if ((baseline)); then
  echo "baseline check failed (exit $baseline): see above" >&2
  exit "$baseline"
fi
