#!/usr/bin/env bash
# Builds the project's own code under sanitizers in a build folder of its own (VWC_SANITIZE in
# cmake/CompilerOptions.cmake: -O1 -g1, no benchmarks) and runs tests there:
#   address: AddressSanitizer + UndefinedBehaviorSanitizer (with LeakSanitizer), built with clang
#            (its ASan + UBSan compile costs about what GCC's -O3 release build does; GCC's about
#            1.8 times that), in build-asan; every test binary (all of CTest) unless TARGETs are
#            given;
#   thread:  ThreadSanitizer, built with clang (cheaper to compile than GCC's, as for address), in
#            build-tsan: the tests of the threaded code of
#            TARGETs (default vwc_core_tests vwc_sim_tests vwc_eval_gl_tests vwc_window_tests):
#            core's runtime and virtual clock; sim's loopback sink (its render-ahead thread), the
#            live sink (its scheduler thread, on OpenAL Soft's null device) and `vwc audio`/
#            `vwc run`; eval's runner with 1 and 2 worker threads (its pool);
#            the window's engine, its device thread paced by the wall clock with the live radar
#            and the UI thread's controls (Engine.*, headless: OSMesa, no display) and driven
#            frame by frame into a loopback device.
# A finding fails its test (scripts/sanitizer_env.sh). Usage: scripts/sanitize.sh address|thread [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:?usage: scripts/sanitize.sh address|thread [TARGET...]}
shift
targets=("$@")
filter='*'
case $kind in
  address)
    sanitize=address,undefined
    build=${VWC_ASAN_BUILD:-build-asan}
    compilers=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
    ;;
  thread)
    sanitize=thread
    build=${VWC_TSAN_BUILD:-build-tsan}
    compilers=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
    ((${#targets[@]})) || targets=(vwc_core_tests vwc_sim_tests vwc_eval_gl_tests vwc_window_tests)
    filter='PointCloudProvider.*:Runtime.*:LockstepDriver.*:VirtualClockRuntime.*:LoopbackSink.*'
    filter+=':LiveSink.*:AudioCommand.*:RunCommand.*:Runner.*'
    filter+=':Engine.*:SimWindow.BuzzSoundsThroughTheLoopbackDeviceWhileVibrating'
    ;;
  *)
    echo "sanitize: unknown kind '$kind' (address or thread)" >&2
    exit 1
    ;;
esac
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
# the tests are listed at build time (gtest_discover_tests), so the options hold for the build too
source scripts/sanitizer_env.sh
# a folder configured with another compiler (before the address build moved to clang) starts anew
if [[ -f $build/CMakeCache.txt ]] && ((${#compilers[@]})) &&
  ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' "$build/CMakeCache.txt"; then
  rm -rf "$build"
fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DVWC_SANITIZE="$sanitize" -DVWC_BENCHMARKS=OFF \
  "${compilers[@]}" "${launcher[@]}" >/dev/null
# The one exception: Debian's PCL is built as C++14, where Eigen gives its classes an aligned
# operator new (malloc); our C++20 code deletes them with the standard one. Only the test that
# compares with pcl::SACSegmentation (whose model PCL's library allocates) meets it: it runs with
# ASan's alloc_dealloc_mismatch check off, every other test with it on.
pcl_alloc_tests='SegmentPlanePcl.*'
if ((${#targets[@]} == 0)); then
  cmake --build "$build" -j"$(nproc)"
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -E "${pcl_alloc_tests%.*}"
  ASAN_OPTIONS=$ASAN_OPTIONS:alloc_dealloc_mismatch=0 \
    ctest --test-dir "$build" --output-on-failure -R "${pcl_alloc_tests%.*}"
  exit
fi
# (the tests that spawn `vwc` depend on it: they run the sanitized one)
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
for target in "${targets[@]}"; do
  echo "sanitize ($sanitize): $target"
  "$build/$target" --gtest_brief=1 --gtest_filter="$filter-$pcl_alloc_tests"
  [[ $kind == thread ]] && continue
  ASAN_OPTIONS=$ASAN_OPTIONS:alloc_dealloc_mismatch=0 \
    "$build/$target" --gtest_brief=1 --gtest_filter="$pcl_alloc_tests"
done
