#!/usr/bin/env bash
# Builds and runs every test, under sanitizers and as shipped:
#  1. the project under AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer), built
#     with clang in build-asan, and all of CTest there (scripts/sanitize.sh address): GoogleTest
#     (the GL and audio tests run on OSMesa and OpenAL's loopback device, no GPU or sound card
#     needed; without a context they fail), the window under Xvfb, the Slurm sweep;
#  2. the release build as the main job ships it (build/, GCC -O3 with the per-file float flags)
#     and all of CTest there;
#  3. with its vwc, the evaluation's baseline check on a shortened run (the first 8 frames of
#     every scene, and the real recordings of eval/real/; exit 3 on a regression, reported last),
#     with the speed ratios against the committed ones (notes);
#  4. the threaded code under ThreadSanitizer (clang, build-tsan; scripts/sanitize.sh thread): the
#     runtime, the audio sinks' threads, the eval runner's worker pool, the window engine's device
#     thread against the UI thread;
#  5. the readers of untrusted input under ASan + UBSan and each of their libFuzzer targets for
#     10 s (scripts/fuzz.sh; clang and the sanitizer runtimes are required, not optional);
#  6. that nothing above changed the source tree (git status --porcelain as it was at the start).
# Time on a fresh clone without ccache, 2 cores: see docs/sanitizers.md.
set -euo pipefail
cd "$(dirname "$0")/.."
tree_status() { git status --porcelain --untracked-files=all 2>/dev/null || true; }
status_before=$(tree_status)
scripts/bootstrap.sh --no-build
source scripts/sanitizer_env.sh
scripts/sanitize.sh address
scripts/bootstrap.sh build
ctest --test-dir build --output-on-failure -j"$(nproc)"
baseline=0
rm -rf build/ci_report
build/vwc eval --real --frames 8 --baseline eval/baseline_ci.json --report build/ci_report ||
  baseline=$?
scripts/sanitize.sh thread
scripts/fuzz.sh 10
if [[ $(tree_status) != "$status_before" ]]; then
  echo "the tests changed the source tree (git status --porcelain):" >&2
  diff <(echo "$status_before") <(tree_status) >&2 || true
  exit 1
fi
if ((baseline)); then
  echo "baseline check failed (exit $baseline): see above" >&2
  exit "$baseline"
fi
