cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian 12's VTK 9.1 and PCL configs need MPI::MPI_C (see below).
project(virtual_white_cane VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(cmake/CompilerOptions.cmake)

# --- dependencies (Debian 12 packages, scripts/bootstrap.sh) ---------------------------------
# Debian 12 pitfall: PCL's and VTK 9.1's configs reference MPI::MPI_C; find it first.
find_package(MPI COMPONENTS C REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOGeometry IOPLY IOXML FiltersCore)
find_package(PCL REQUIRED COMPONENTS common io sample_consensus segmentation)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(glm REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
if(VWC_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(OPENAL REQUIRED IMPORTED_TARGET openal)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)

# --- core/input: the input checks every reader uses (bounded reads, numbers by field, limits,
# checked JSON): the lowest room, standard library and nlohmann's JSON only ---------------------
add_library(vwc_input
  core/input/input_checks.cpp
  core/input/json_file.cpp
)
target_include_directories(vwc_input PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_input PUBLIC nlohmann_json::nlohmann_json)
vwc_target_policy(vwc_input)

# --- core: the device pipeline (Eigen, PCL, OpenCV only) --------------------------------------
add_library(vwc_core
  core/intrinsics.cpp
  core/sensor_frame.cpp
  core/adaptive_ground.cpp
  core/ground_detection.cpp
  core/method_registry.cpp
  core/methods/combined.cpp
  core/methods/vdisparity.cpp
  core/methods/ransac.cpp
  core/plane_model.cpp
  core/least_squares_plane.cpp
  core/pipeline.cpp
  core/polar_histogram.cpp
  core/warnings.cpp
  core/hazard.cpp
  core/runtime.cpp
  core/virtual_clock_runtime.cpp
  core/parameters.cpp
)
target_include_directories(vwc_core PUBLIC ${CMAKE_SOURCE_DIR})
# the plane model's sums must round as PCL's library does: no fused multiply-adds (core/plane_model.cpp)
set_source_files_properties(core/plane_model.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# the hazard detector's v-disparity plane sums its moments across lanes where the loop says so
# (`omp simd reduction`, no OpenMP run time; kept for its bits, not its speed: core/hazard.cpp);
# clang's sanitizer and fuzz builds (-O1) do not vectorise it, which it would otherwise report as an
# error under -Werror
set_source_files_properties(core/hazard.cpp PROPERTIES COMPILE_OPTIONS
  "-fopenmp-simd;$<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>")
# multipath's sums over the senders vectorise only when their order may change (deterministic for
# a build: the same binary gives the same bytes); kept speed trick (issue 25): without these flags
# `vwc render office_clutter --sensor realistic --bench` renders x1.13 fewer frames a second (10
# interleaved pairs, min x1.02; process CPU time x1.11; load average 12 on 2 cores), and other bytes
set_source_files_properties(renderer/multipath.cpp PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fassociative-math;-fno-signed-zeros;-fno-trapping-math")
# the ToF model's per-pixel loops compute both sides of a select (a division where the pixel sees
# nothing included), which the vectoriser may do only when no FP operation traps; the values stay
# those of the scalar code (no reassociation); kept speed trick (issue 25), its gain beside
# the loops' "ivdep" in renderer/tof_model.cpp
set_source_files_properties(renderer/tof_model.cpp PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
target_link_libraries(vwc_core PUBLIC vwc_input Eigen3::Eigen ${PCL_COMMON_LIBRARIES}
  ${PCL_SAMPLE_CONSENSUS_LIBRARIES} opencv_core opencv_imgproc
  Threads::Threads)
target_include_directories(vwc_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
vwc_target_policy(vwc_core)

# --- scenes: scene model, builders, the YAML format, the library -----------------------------
add_library(vwc_scenes
  scenes/scene.cpp
  scenes/trajectory.cpp
  scenes/builders.cpp
  scenes/scene_file.cpp
  scenes/mesh_import.cpp
  scenes/module.cpp
  scenes/yaml_reader.cpp
)
target_include_directories(vwc_scenes PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_scenes PUBLIC vwc_input Eigen3::Eigen PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
target_compile_definitions(vwc_scenes PRIVATE
  VWC_SCENE_LIBRARY_DIR="${CMAKE_SOURCE_DIR}/scenes/library"
  VWC_MODULE_DIR="$<TARGET_FILE_DIR:vwc_pcd_pcl>")
vwc_target_policy(vwc_scenes)

# --- modules: parts opened on first use (scenes/module.h), so that a process loads PCL's io
# library (and VTK, OpenNI, boost with it: ~50 shared objects, ~38 ms per start) only when it
# reads a PCD. Meshes are read by our own code (scenes/mesh_import.cpp) -------------------------
add_library(vwc_pcd_pcl MODULE sim/io/pcd_pcl.cpp)
target_include_directories(vwc_pcd_pcl PRIVATE ${CMAKE_SOURCE_DIR})
target_include_directories(vwc_pcd_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(vwc_pcd_pcl PRIVATE ${PCL_IO_LIBRARIES})
vwc_target_policy(vwc_pcd_pcl)
add_library(vwc_vtk_io MODULE sim/io/vtk_export_vtk.cpp)
target_include_directories(vwc_vtk_io PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_vtk_io PRIVATE Eigen3::Eigen VTK::CommonCore VTK::CommonDataModel
  VTK::IOXML)
vwc_target_policy(vwc_vtk_io)
# whatever uses scenes or sim has its modules built beside it
add_dependencies(vwc_scenes vwc_pcd_pcl)

# --- renderer: the simulated ToF sensor (OSMesa, GLM) ----------------------------------------
add_library(vwc_renderer
  renderer/depth_image.cpp
  renderer/sensor_profile.cpp
  renderer/sensor_parameters.cpp
  renderer/gl_renderer.cpp
  renderer/ray_caster.cpp
  renderer/tof_model.cpp
  renderer/multipath.cpp
  renderer/simulator.cpp
)
target_include_directories(vwc_renderer PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_renderer PUBLIC vwc_core vwc_scenes PRIVATE PkgConfig::OSMESA glm::glm
  yaml-cpp)
target_compile_definitions(vwc_renderer PRIVATE
  VWC_PROFILE_DIR="${CMAKE_SOURCE_DIR}/renderer/profiles")
vwc_target_policy(vwc_renderer)

# --- eval: metrics, runner, reports, baselines, calibration (core, scenes, renderer) ----------
add_library(vwc_eval
  eval/bench.cpp
  eval/params_file.cpp
  eval/tune.cpp
  eval/params_json.cpp
  eval/params_table.cpp
  eval/true_polar_histogram.cpp
  eval/metrics.cpp
  eval/timing_metrics.cpp
  eval/hazard_metrics.cpp
  eval/hazard_truth.cpp
  eval/runner.cpp
  eval/report.cpp
  eval/report_merge.cpp
  eval/baseline.cpp
  eval/baseline_json.cpp
  eval/thesis.cpp
  eval/html_report.cpp
  eval/calibration.cpp
  eval/sensor_validation.cpp
  eval/sensor_ablation.cpp
  eval/depth_png.cpp
  eval/real_recordings.cpp
)
target_include_directories(vwc_eval PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_eval PUBLIC vwc_core vwc_scenes vwc_renderer nlohmann_json::nlohmann_json
  PRIVATE PNG::PNG)
target_compile_definitions(vwc_eval PRIVATE
  VWC_PROFILE_DIR="${CMAKE_SOURCE_DIR}/renderer/profiles"
  VWC_TOF_DATA_DIR="${CMAKE_SOURCE_DIR}/eval/data/tof"
  VWC_REAL_DIR="${CMAKE_SOURCE_DIR}/eval/real")
vwc_target_policy(vwc_eval)

# --- sim/: the programs, one room and one library each (README.md, "Folders"); tests/sim/
# rooms_test.cpp checks what each room may include. Lowest first:
# process settings (memory prefault and locking for the threads that must not page-fault)
add_library(vwc_sim_process sim/process/prefault.cpp)
target_include_directories(vwc_sim_process PUBLIC ${CMAKE_SOURCE_DIR})
vwc_target_policy(vwc_sim_process)
# the file formats: frames folders, PCD, PNG, overlays, run JSON, VTK export, the frame sources
add_library(vwc_sim_io
  sim/io/atomic_output.cpp
  sim/io/frame_io.cpp
  sim/io/frame_source.cpp
  sim/io/overlay.cpp
  sim/io/pcd_reader.cpp
  sim/io/pcd_writer.cpp
  sim/io/png_io.cpp
  sim/io/report_json.cpp
  sim/io/vtk_export.cpp
)
target_include_directories(vwc_sim_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_sim_io PUBLIC vwc_core vwc_scenes vwc_renderer vwc_eval
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG)
add_dependencies(vwc_sim_io vwc_pcd_pcl vwc_vtk_io)
vwc_target_policy(vwc_sim_io)
# audio: the HRTF radar's sound into OpenAL Soft, live or through its loopback device into WAV
add_library(vwc_sim_audio sim/audio/audio_render.cpp sim/audio/audio_sink.cpp)
target_include_directories(vwc_sim_audio PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_sim_audio PUBLIC vwc_core PRIVATE vwc_sim_process PkgConfig::OPENAL)
vwc_target_policy(vwc_sim_audio)
# the device engine behind the window: its device thread, the host interface the window calls,
# the snapshot it draws, the script it plays headless
add_library(vwc_sim_engine sim/engine/engine.cpp sim/engine/script.cpp)
target_include_directories(vwc_sim_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_sim_engine PUBLIC vwc_core vwc_scenes vwc_renderer vwc_eval
  PRIVATE vwc_sim_io vwc_sim_audio yaml-cpp)
vwc_target_policy(vwc_sim_engine)
# the command line: `vwc` and its subcommands (a library so tests can reach it, and a thin main)
add_library(vwc_cli
  sim/cli/cli.cpp
  sim/cli/commands_audio.cpp
  sim/cli/commands_bench.cpp
  sim/cli/commands_eval.cpp
  sim/cli/commands_methods.cpp
  sim/cli/commands_render.cpp
  sim/cli/commands_run.cpp
  sim/cli/commands_scenes.cpp
  sim/cli/commands_sim.cpp
  sim/cli/commands_soak.cpp
  sim/cli/commands_tune.cpp
  sim/cli/commands_params.cpp
  sim/cli/commands_validate.cpp
)
target_include_directories(vwc_cli PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vwc_cli PUBLIC vwc_sim_io vwc_sim_audio vwc_sim_engine vwc_sim_process
  CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json PNG::PNG)
add_dependencies(vwc_cli vwc_window)
vwc_target_policy(vwc_cli)

# --- the simulator window (`vwc sim`): a module opened on first use, so that the other commands
# load no X, GLFW or GL library. It calls the device only through sim/engine/host.h (virtual),
# so it links none of the workbench: -z defs proves it. Dear ImGui's GLFW and OpenGL 3 backends
# are compiled from the sources libimgui-dev ships (not ours: no -Werror on them).
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(vwc_imgui_backends OBJECT ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
set_target_properties(vwc_imgui_backends PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(vwc_imgui_backends PRIVATE /usr/include/imgui/backends)
target_link_libraries(vwc_imgui_backends PRIVATE PkgConfig::IMGUI PkgConfig::GLFW)
add_library(vwc_window MODULE
  sim/window/window_main.cpp
  sim/window/gl_functions.cpp
  sim/window/canvas_cache.cpp
  sim/window/panel_world.cpp
  sim/window/panel_device_view.cpp
  sim/window/panel_vdisparity.cpp
  sim/window/panel_polar.cpp
  sim/window/panel_map.cpp
  sim/window/panel_timeline.cpp
  sim/window/panel_controls.cpp
  sim/window/panel_help.cpp
  $<TARGET_OBJECTS:vwc_imgui_backends>
)
target_include_directories(vwc_window PRIVATE ${CMAKE_SOURCE_DIR})
target_include_directories(vwc_window SYSTEM PRIVATE /usr/include/imgui/backends)
target_link_libraries(vwc_window PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(vwc_window PRIVATE Eigen3::Eigen PkgConfig::IMGUI PkgConfig::GLFW
  Threads::Threads ${CMAKE_DL_LIBS})
# every symbol resolved at link time (the module reaches the device only through host.h); not
# under clang's sanitizers, whose run time only the executable links (the module's calls into
# it resolve when vwc loads it)
if(NOT (VWC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  target_link_options(vwc_window PRIVATE -Wl,-z,defs)
endif()
vwc_target_policy(vwc_window)

add_executable(vwc sim/cli/main.cpp)
target_link_libraries(vwc PRIVATE vwc_cli)
vwc_target_policy(vwc)

# --- benchmarks: Google Benchmark of the stages (`vwc bench` is the Table 5.1 view) -----------
if(VWC_BENCHMARKS)
  add_executable(vwc_benchmarks eval/stage_benchmarks.cpp)
  target_link_libraries(vwc_benchmarks PRIVATE vwc_renderer benchmark::benchmark)
  vwc_target_policy(vwc_benchmarks)
endif()

# --- tests: one executable per folder, so the folders build and fail independently -------------
enable_testing()
include(GoogleTest)
function(vwc_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE VWC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  vwc_target_policy(${name})
  if(VWC_SANITIZE)
    # the tests' own code unoptimised (the code they test stays at -O1): it compiles in about
    # half the time, and its checks are as strict
    target_compile_options(${name} PRIVATE -O0)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 LABELS "${ARG_LABELS}")
endfunction()

# the core tests also link PCL's segmentation library, to check core's plane fit against it
vwc_test_suite(vwc_core_tests LIBS vwc_core ${PCL_SEGMENTATION_LIBRARIES} SOURCES
  tests/core/intrinsics_test.cpp
  tests/core/dependency_test.cpp
  tests/core/ground_detection_test.cpp
  tests/core/method_registry_test.cpp
  tests/core/adaptive_ground_test.cpp
  tests/core/polar_histogram_test.cpp
  tests/core/warnings_test.cpp
  tests/core/hazard_test.cpp
  tests/core/runtime_test.cpp
  tests/core/virtual_clock_runtime_test.cpp
  tests/core/plane_fit_test.cpp
  tests/core/least_squares_plane_test.cpp
  tests/function_length_test.cpp
  tests/core/parameters_test.cpp
)
vwc_test_suite(vwc_scenes_tests LIBS vwc_scenes vwc_renderer SOURCES
  tests/scenes/trajectory_test.cpp
  tests/scenes/builders_test.cpp
  tests/scenes/scene_file_test.cpp
  tests/scenes/module_test.cpp
  tests/scenes/hostile_input_test.cpp
)
vwc_test_suite(vwc_renderer_tests LIBS vwc_renderer LABELS gl SOURCES
  tests/renderer/gl_renderer_test.cpp
  tests/renderer/tof_model_test.cpp
  tests/renderer/tof_effects_test.cpp
  tests/renderer/simulator_test.cpp
)
vwc_test_suite(vwc_sim_tests LIBS vwc_cli nlohmann_json::nlohmann_json PkgConfig::SNDFILE PNG::PNG
  SOURCES
  tests/sim/render_command_test.cpp
  tests/sim/run_command_test.cpp
  tests/sim/audio_test.cpp
  tests/sim/validate_command_test.cpp
  tests/sim/depth_png_test.cpp
  tests/sim/vtk_export_test.cpp
  tests/sim/hostile_input_test.cpp
  tests/sim/hostile_input_crash_test.cpp
  tests/sim/hostile_input_output_test.cpp
  tests/sim/hostile_input_message_test.cpp
  tests/sim/methods_command_test.cpp
  tests/sim/rooms_test.cpp
  tests/sim/params_command_test.cpp
  tests/sim/docs_test.cpp
)
target_compile_definitions(vwc_sim_tests PRIVATE VWC_BINARY="$<TARGET_FILE:vwc>")
add_dependencies(vwc_sim_tests vwc)
vwc_test_suite(vwc_eval_tests LIBS vwc_eval SOURCES
  tests/eval/metrics_test.cpp
  tests/eval/timing_metrics_test.cpp
  tests/eval/hazard_truth_test.cpp
  tests/eval/true_polar_histogram_test.cpp
  tests/eval/baseline_test.cpp
  tests/eval/report_test.cpp
  tests/eval/calibration_test.cpp
  tests/eval/dependency_test.cpp
  tests/eval/sensor_validation_test.cpp
  tests/eval/params_file_test.cpp
  tests/eval/params_table_test.cpp
  tests/eval/real_recordings_test.cpp
  tests/eval/json_input_test.cpp
)
vwc_test_suite(vwc_eval_gl_tests LIBS vwc_eval LABELS gl SOURCES
  tests/eval/runner_test.cpp
  tests/eval/eval_command_test.cpp
  tests/eval/tune_test.cpp
  tests/eval/tune_command_test.cpp
)
target_compile_definitions(vwc_eval_gl_tests PRIVATE VWC_BINARY="$<TARGET_FILE:vwc>")
add_dependencies(vwc_eval_gl_tests vwc)

# the simulator window under Xvfb (issue 12): the tests run through xvfb-run, on Mesa's llvmpipe;
# without a display or an OpenGL 3.3 context the window does not open and the tests fail
find_program(XVFB_RUN xvfb-run REQUIRED)
add_executable(vwc_window_tests tests/sim/window_test.cpp)
target_link_libraries(vwc_window_tests PRIVATE vwc_cli nlohmann_json::nlohmann_json PNG::PNG
  GTest::gtest_main)
target_compile_definitions(vwc_window_tests PRIVATE VWC_BINARY="$<TARGET_FILE:vwc>")
add_dependencies(vwc_window_tests vwc vwc_window)
vwc_target_policy(vwc_window_tests)
add_test(NAME vwc_window_tests COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x900x24"
  $<TARGET_FILE:vwc_window_tests>)
# COST: the two longest tests start first (a fresh clone has no timings for ctest to order by)
set_tests_properties(vwc_window_tests PROPERTIES LABELS "gl;window" TIMEOUT 300 COST 1000)
if(VWC_SANITIZE MATCHES "address")
  # the window draws through Mesa's GLX driver, which leaves blocks that only the code of a library
  # it unloaded points at; LeakSanitizer cannot name that library (an "unknown module"), so the
  # window's test runs with the leak check off, ASan and UBSan on (scripts/sanitizer_env.sh)
  set_property(TEST vwc_window_tests APPEND PROPERTY ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0")
endif()

# the sharded evaluation on a real Slurm the test starts itself (issue 15): munged, slurmctld and
# slurmd on loopback, a 4-shard eval, the merge against the unsharded report; it uses both CPUs
add_test(NAME vwc_slurm_integration
  COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm/slurm_integration.sh $<TARGET_FILE:vwc>)
set_tests_properties(vwc_slurm_integration PROPERTIES LABELS "gl;slurm" TIMEOUT 120 COST 900
  RUN_SERIAL TRUE)
