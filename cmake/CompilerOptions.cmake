# The build policy of the project's own targets, in one place.
option(VWC_WERROR "Treat warnings as errors on the project's own targets" ON)
option(VWC_TSAN "Build with ThreadSanitizer" OFF)

function(vwc_target_policy target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # GCC 12 false positives at -O2 in library headers: -Wrestrict on std::string concatenation
  # (GCC bug 105329) and -Wmaybe-uninitialized inside nlohmann::json iterators
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-restrict -Wno-maybe-uninitialized
                                           $<$<BOOL:${VWC_WERROR}>:-Werror>)
  if(VWC_TSAN)
    target_compile_options(${target} PRIVATE -fsanitize=thread -g)
    target_link_options(${target} PUBLIC -fsanitize=thread)
  endif()
endfunction()
