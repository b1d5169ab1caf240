# The sanitizers' run-time options, for scripts/sanitize.sh and scripts/test.sh (sourced).
# A finding stops the process with a non-zero status: ASan's and LeakSanitizer's always,
# UBSan's with halt_on_error (the builds also use -fno-sanitize-recover=all). The suppression
# files name only libraries that are not built with the sanitizer, never our code.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$root/tests/ubsan.supp}
export TSAN_OPTIONS=${TSAN_OPTIONS:-suppressions=$root/tests/tsan.supp:halt_on_error=1}
unset root
