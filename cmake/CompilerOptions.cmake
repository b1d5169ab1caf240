# The build policy of the project's own targets, in one place.
option(VWC_WERROR "Treat warnings as errors on the project's own targets" ON)
# Sanitizers of the project's own targets (issue 13), for a build folder of their own:
# address,undefined (the whole test suite, scripts/test.sh) or thread (the runtime tests). Their
# code is compiled at -O1 -g1: the test suite's time in CI, with line numbers in the reports.
set(VWC_SANITIZE "" CACHE STRING "Sanitizers for the project's own targets: address,undefined or thread")
option(VWC_BENCHMARKS "Build the Google Benchmark executable (not needed in a sanitizer build)" ON)

function(vwc_target_policy target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # GCC 12 false positives at -O2 in library headers: -Wrestrict on std::string concatenation
  # (GCC bug 105329) and -Wmaybe-uninitialized inside nlohmann::json iterators. Clang (the
  # sanitizer build): the hot per-pixel loops combine their conditions with '&' on purpose, so
  # that they have no branches (core/ivdep.h)
  target_compile_options(${target} PRIVATE -Wall -Wextra
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict -Wno-maybe-uninitialized>
                         $<$<CXX_COMPILER_ID:Clang>:-Wno-bitwise-instead-of-logical>
                         $<$<BOOL:${VWC_WERROR}>:-Werror>)
  if(VWC_SANITIZE)
    # an error of UBSan stops the test as ASan's do; frame pointers for the stacks
    target_compile_options(${target} PRIVATE -fsanitize=${VWC_SANITIZE} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all -O1 -g1)
    # a sanitized build's times say nothing about the release's (vwc bench's speed ratios)
    target_compile_definitions(${target} PRIVATE VWC_SANITIZED)
    target_link_options(${target} PUBLIC -fsanitize=${VWC_SANITIZE})
  endif()
endfunction()
