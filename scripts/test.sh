#!/usr/bin/env bash
# Builds and runs every test: the evaluation's baseline check on a shortened run (the first 8
# frames of every scene, and the real recordings of eval/real/; exit 3 on a regression), then
# GoogleTest through CTest (the GL and audio tests run on OSMesa and OpenAL's loopback device, no
# GPU or sound card needed), then the core and scenes tests under ASan + UBSan and core's runtime
# tests under TSan (scripts/sanitize.sh: build-asan, build-tsan, -O1 -g1), then the readers of untrusted input
# under ASan + UBSan and each of their libFuzzer targets for 10 s (scripts/fuzz.sh; clang and the
# sanitizer runtimes are required, not optional).
# Time on a fresh clone without ccache, 2 cores: the last CI took 18.5 min with 20 s a fuzz
# target; the sanitizer steps add about 7 min (estimated, not measured on a fresh clone: 39
# translation units under ASan + UBSan at 1.8x and 19 under TSan at 0.9x the compile CPU time of
# the release build's), the shorter fuzz runs take 50 s off: about 25 min in all. With a warm
# ccache the whole command took 4 min 4 s here.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh build
baseline=0
rm -rf build/ci_report  # a report of a vwc before issue 13 lacks the .vwc-output marker
build/vwc eval --real --frames 8 --baseline eval/baseline_ci.json --report build/ci_report || baseline=$?
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
scripts/sanitize.sh address vwc_core_tests vwc_scenes_tests
scripts/sanitize.sh thread vwc_core_tests
scripts/fuzz.sh 10
if ((baseline)); then
  echo "baseline check failed (exit $baseline): see above" >&2
  exit "$baseline"
fi
