#!/usr/bin/env bash
# Builds and runs every test, all of them under sanitizers:
#  1. the project under AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer), built
#     with clang in build-asan, and all of CTest there (scripts/sanitize.sh address): GoogleTest
#     (the GL and audio tests run on OSMesa and OpenAL's loopback device, no GPU or sound card
#     needed), the window under Xvfb, the Slurm sweep;
#  2. with its vwc, the evaluation's baseline check on a shortened run (the first 8 frames of
#     every scene, and the real recordings of eval/real/; exit 3 on a regression, reported last);
#  3. core's runtime tests under ThreadSanitizer (GCC, build-tsan);
#  4. the readers of untrusted input under ASan + UBSan and each of their libFuzzer targets for
#     10 s (scripts/fuzz.sh; clang and the sanitizer runtimes are required, not optional).
# The release build (build/, GCC -O3) is the main job's (scripts/main.sh); the tests run against
# the same code compiled by clang at -O1 with every access checked, which costs about as much
# to compile as the release build and about three times as much to run.
# Time on a fresh clone without ccache, 2 cores: 26 min 27 s here (README, "Threads and sanitizers").
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh --no-build
source scripts/sanitizer_env.sh
asan=${VWC_ASAN_BUILD:-build-asan}
scripts/sanitize.sh address
baseline=0
rm -rf "$asan/ci_report"
"$asan/vwc" eval --real --frames 8 --baseline eval/baseline_ci.json --report "$asan/ci_report" ||
  baseline=$?
scripts/sanitize.sh thread
scripts/fuzz.sh 10
if ((baseline)); then
  echo "baseline check failed (exit $baseline): see above" >&2
  exit "$baseline"
fi
