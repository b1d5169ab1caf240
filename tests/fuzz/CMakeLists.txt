# The parsers under AddressSanitizer + UndefinedBehaviorSanitizer, built with clang on their own
# (issue 13): a libFuzzer target per reader and the parsers' tests. Only the readers of untrusted
# input are instrumented, to keep CI's time small; the rest of vwc is not linked in.
# Configured by scripts/fuzz.sh:  cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
cmake_minimum_required(VERSION 3.25)
project(vwc_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
get_filename_component(VWC_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

find_package(MPI COMPONENTS C REQUIRED)  # Debian 12: PCL's config needs MPI::MPI_C
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PCL REQUIRED COMPONENTS common io sample_consensus)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)

set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# the readers of untrusted input, with coverage for libFuzzer (harmless without it)
add_library(vwc_parsers STATIC
  ${VWC_ROOT}/scenes/scene.cpp
  ${VWC_ROOT}/scenes/trajectory.cpp
  ${VWC_ROOT}/scenes/builders.cpp
  ${VWC_ROOT}/scenes/scene_file.cpp
  ${VWC_ROOT}/scenes/mesh_import.cpp
  ${VWC_ROOT}/scenes/module.cpp
  ${VWC_ROOT}/scenes/yaml_reader.cpp
  ${VWC_ROOT}/core/input/input_checks.cpp
  ${VWC_ROOT}/core/intrinsics.cpp
  ${VWC_ROOT}/core/input/json_file.cpp
  ${VWC_ROOT}/eval/depth_png.cpp
  ${VWC_ROOT}/sim/io/pcd_reader.cpp
)
target_include_directories(vwc_parsers PUBLIC ${VWC_ROOT})
target_include_directories(vwc_parsers SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_options(vwc_parsers PUBLIC ${SANITIZE} PRIVATE -fsanitize=fuzzer-no-link -Wall
                       -Wextra -Werror)
target_link_options(vwc_parsers PUBLIC -fsanitize=address,undefined)
target_link_libraries(vwc_parsers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp
                      PNG::PNG ${CMAKE_DL_LIBS})
target_compile_definitions(vwc_parsers PRIVATE
  VWC_SCENE_LIBRARY_DIR="${VWC_ROOT}/scenes/library"
  VWC_MODULE_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# PCL's reader, opened by sim/io/pcd_reader.cpp as in vwc (PCL itself is not instrumented)
add_library(vwc_pcd_pcl MODULE ${VWC_ROOT}/sim/io/pcd_pcl.cpp)
target_include_directories(vwc_pcd_pcl PRIVATE ${VWC_ROOT})
target_include_directories(vwc_pcd_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_options(vwc_pcd_pcl PRIVATE ${SANITIZE})
target_link_options(vwc_pcd_pcl PRIVATE -fsanitize=address,undefined)
target_link_libraries(vwc_pcd_pcl PRIVATE ${PCL_IO_LIBRARIES})
add_dependencies(vwc_parsers vwc_pcd_pcl)

# the readers that sit on the pipeline's own types (issue 24): sensor profiles, params files,
# reports (`vwc report merge`/`compare`), baselines (with their speed ratios, eval/bench.h) and
# the real recordings' manifest, with what they need of core and eval (the pipeline's parameters,
# the counts a report pools); no renderer or GL
add_library(vwc_eval_readers STATIC
  ${VWC_ROOT}/eval/baseline_json.cpp
  ${VWC_ROOT}/core/sensor_frame.cpp
  ${VWC_ROOT}/core/adaptive_ground.cpp
  ${VWC_ROOT}/core/ground_detection.cpp
  ${VWC_ROOT}/core/plane_model.cpp
  ${VWC_ROOT}/core/least_squares_plane.cpp
  ${VWC_ROOT}/core/pipeline.cpp
  ${VWC_ROOT}/core/method_registry.cpp
  ${VWC_ROOT}/core/methods/combined.cpp
  ${VWC_ROOT}/core/methods/vdisparity.cpp
  ${VWC_ROOT}/core/methods/ransac.cpp
  ${VWC_ROOT}/core/polar_histogram.cpp
  ${VWC_ROOT}/core/warnings.cpp
  ${VWC_ROOT}/core/hazard.cpp
  ${VWC_ROOT}/core/runtime.cpp
  ${VWC_ROOT}/core/virtual_clock_runtime.cpp
  ${VWC_ROOT}/core/parameters.cpp
  ${VWC_ROOT}/renderer/sensor_profile.cpp
  ${VWC_ROOT}/renderer/sensor_parameters.cpp
  ${VWC_ROOT}/eval/params_file.cpp
  ${VWC_ROOT}/eval/params_json.cpp
  ${VWC_ROOT}/eval/report.cpp
  ${VWC_ROOT}/eval/report_merge.cpp
  ${VWC_ROOT}/eval/metrics.cpp
  ${VWC_ROOT}/eval/timing_metrics.cpp
  ${VWC_ROOT}/eval/hazard_metrics.cpp
  ${VWC_ROOT}/eval/true_polar_histogram.cpp
  ${VWC_ROOT}/eval/thesis.cpp
  ${VWC_ROOT}/eval/baseline.cpp
  ${VWC_ROOT}/eval/bench.cpp
  ${VWC_ROOT}/eval/real_recordings.cpp
)
# (the warnings of the project's own targets, cmake/CompilerOptions.cmake, as clang gives them)
target_compile_options(vwc_eval_readers PRIVATE -fsanitize=fuzzer-no-link -fopenmp-simd -Wall
                       -Wextra -Werror -Wno-pass-failed -Wno-bitwise-instead-of-logical)
target_compile_definitions(vwc_eval_readers PRIVATE
  VWC_PROFILE_DIR="${VWC_ROOT}/renderer/profiles"
  VWC_REAL_DIR="${VWC_ROOT}/eval/real")
target_link_libraries(vwc_eval_readers PUBLIC vwc_parsers ${PCL_COMMON_LIBRARIES}
                      ${PCL_SAMPLE_CONSENSUS_LIBRARIES} opencv_core opencv_imgproc)

foreach(target fuzz_scene_yaml fuzz_mesh fuzz_pcd fuzz_json fuzz_cli_numbers fuzz_sensor_profile
        fuzz_params_file fuzz_report_json fuzz_real_manifest)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE vwc_parsers)
endforeach()
foreach(target fuzz_json fuzz_sensor_profile fuzz_params_file fuzz_report_json fuzz_real_manifest)
  target_link_libraries(${target} PRIVATE vwc_eval_readers)
endforeach()
target_compile_definitions(fuzz_real_manifest PRIVATE VWC_ROOT="${VWC_ROOT}")
