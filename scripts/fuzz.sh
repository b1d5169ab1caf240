#!/usr/bin/env bash
# Builds the readers of untrusted input with clang under AddressSanitizer + UndefinedBehavior-
# Sanitizer and libFuzzer's coverage (tests/fuzz, its own build folder; their tests run with the
# whole suite under the same sanitizers, scripts/sanitize.sh address), then each libFuzzer target for
# SECONDS (default 60) from its committed seed corpus (tests/fuzz/corpus/<target>, copied: the
# committed one stays as it is). Exit 1 on any finding; the input that found
# it is left in the build folder (<target>-crash-...). Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${VWC_FUZZ_BUILD:-build-fuzz}
targets=(fuzz_scene_yaml fuzz_mesh fuzz_pcd fuzz_json fuzz_cli_numbers fuzz_sensor_profile
  fuzz_params_file fuzz_report_json fuzz_real_manifest)
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ is missing (scripts/bootstrap.sh installs clang and libclang-rt-14-dev)" >&2
  exit 1
fi
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S tests/fuzz -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  "${launcher[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for target in "${targets[@]}"; do
  work=$(mktemp -d)
  cp tests/fuzz/corpus/"$target"/* "$work"/
  log="$build/$target.log"
  if ! "$build/$target" -max_total_time="$seconds" -seed=1 -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/$target-" "$work" >"$log" 2>&1; then
    tail -n 60 "$log" >&2
    rm -rf "$work"
    echo "fuzz: $target found a problem (input in $build/$target-*, log $log)" >&2
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $target ${seconds}s, $runs runs, corpus $(ls "$work" | wc -l) inputs, no finding"
  rm -rf "$work"
done
