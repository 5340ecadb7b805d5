find_package(GTest REQUIRED)
include(GoogleTest)

# The test processes set their own environment (llvmpipe, GLES 2.0, the
# sanitizers' suppressions) in support/test_environment.cpp: ctest's
# ENVIRONMENT property takes one variable through gtest_discover_tests.
add_library(lucent_test_support STATIC support/pixel_compare.cpp support/gl_fixture.cpp
            support/run_command.cpp
            support/method_compare.cpp)
target_include_directories(lucent_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lucent_test_support PUBLIC lucent GTest::gtest nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(lucent_test_support PUBLIC
  LUCENT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  LUCENT_BINARY="$<TARGET_FILE:lucent_cli>"
  "LUCENT_EMULATOR=\"${CMAKE_CROSSCOMPILING_EMULATOR}\"")
if(LUCENT_SANITIZE)
  target_compile_definitions(lucent_test_support PUBLIC LUCENT_SANITIZE)
endif()

function(lucent_test name label)
  # Linked into each binary (not the archive) so its initializer always runs.
  add_executable(${name} ${ARGN} support/test_environment.cpp)
  target_link_libraries(${name} PRIVATE lucent_test_support GTest::gtest_main)
  add_dependencies(${name} lucent_cli)
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS ${label} ENVIRONMENT MESA_GLES_VERSION_OVERRIDE=2.0 TIMEOUT 300)
endfunction()

lucent_test(unit_tests unit
  unit/scene_file_test.cpp
  unit/evaluator_test.cpp
  unit/camera_test.cpp
  unit/image_test.cpp
  unit/cli_usage_test.cpp
  unit/texgen_test.cpp
  unit/planner_phases_test.cpp
  unit/planner_test.cpp
  unit/tile_test.cpp
  unit/box_sums_test.cpp
  unit/quad_edges_test.cpp
  unit/profile_test.cpp
  unit/light_shapes_test.cpp
  unit/assets_test.cpp
  unit/corpus_generator_test.cpp
  unit/method_test.cpp
  unit/input_queue_test.cpp)
target_link_libraries(unit_tests PRIVATE lucent_corpus)

lucent_test(gl_tests gl
  gl/caps_test.cpp
  gl/debug_names_test.cpp
  gl/state_cache_test.cpp
  gl/shader_test.cpp
  gl/render_target_test.cpp
  gl/unlit_test.cpp
  gl/reference_test.cpp
  gl/demo_test.cpp
  gl/cli_render_test.cpp
  gl/cli_bench_test.cpp
  gl/light_map_test.cpp
  gl/texgen_gl_test.cpp
  gl/program_table_test.cpp
  gl/light_models_test.cpp
  gl/planned_test.cpp
  gl/mesh_test.cpp
  gl/stability_test.cpp
  gl/gles2_api_test.cpp
  gl/context_loss_test.cpp
  gl/out_of_memory_test.cpp
  gl/cli_input_test.cpp)

# The differential test over the random scene corpus (docs/accuracy.md):
# label corpus, so the GLES2-minimum and softpipe reruns of the gl label
# leave it out. The release build runs all 150 seeds, ASan the first 20.
# The cross builds run only the generator's unit test: their figures were
# never measured under qemu, and the known-failure list is x86's.
if(NOT CMAKE_CROSSCOMPILING)
  lucent_test(corpus_tests corpus gl/corpus_test.cpp)
  target_link_libraries(corpus_tests PRIVATE lucent_corpus)
  if(LUCENT_SANITIZE)
    target_compile_definitions(corpus_tests PRIVATE LUCENT_CORPUS_SEEDS=20)
  endif()
endif()

# The app-facing API (gl label: it runs in the GLES2-minimum and softpipe
# reruns too).
lucent_test(api_tests gl gl/api_test.cpp)

# Display backends against servers each test starts and stops (Xvfb,
# weston, a QEMU VM for KMS); label display. Native builds only.
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(display_tests gl/display_test.cpp support/background_process.cpp support/test_environment.cpp)
  target_link_libraries(display_tests PRIVATE lucent_test_support GTest::gtest_main)
  add_dependencies(display_tests lucent_cli)
  if(X11_FOUND)
    target_sources(display_tests PRIVATE support/x11_capture.cpp)
    target_link_libraries(display_tests PRIVATE PkgConfig::X11)
  endif()
  set(kms_crtc "")
  if(KMS_FOUND)
    add_executable(kms_crtc kms/kms_crtc.cpp)
    target_link_libraries(kms_crtc PRIVATE PkgConfig::KMS)
    add_dependencies(display_tests kms_crtc)
    set(kms_crtc $<TARGET_FILE:kms_crtc>)
  endif()
  target_compile_definitions(display_tests PRIVATE "LUCENT_KMS_CRTC=\"${kms_crtc}\""
                             LUCENT_BUILD_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(display_tests
    DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS display ENVIRONMENT MESA_GLES_VERSION_OVERRIDE=2.0 TIMEOUT 400)
endif()

# The layers' direction (docs/architecture.md, "Layers"): every include of
# the library, and no GL or EGL header reached from model/, lighting/ or
# assets/ through any chain of includes.
if(EXISTS /usr/bin/python3)
  add_test(NAME Layers.IncludesFollowTheLayers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layers.py
           ${CMAKE_SOURCE_DIR})
  set_tests_properties(Layers.IncludesFollowTheLayers PROPERTIES LABELS unit)
endif()

# Every scene in the repository against docs/scene.schema.json (Debian's
# python3-jsonschema), and unknown keys refused by the schema as by the loader.
if(EXISTS /usr/bin/python3)
  add_test(NAME SceneSchema.EveryRepositorySceneValidates
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/schema/validate_scenes.py ${CMAKE_SOURCE_DIR})
  set_tests_properties(SceneSchema.EveryRepositorySceneValidates PROPERTIES LABELS unit)
endif()

# The chart script on a committed sample CSV (from `lucent bench --quick` on
# the demo at 400x240); it exits non-zero on any failure.
if(NOT CMAKE_CROSSCOMPILING AND EXISTS /usr/bin/python3)
  add_test(NAME Chart.RunsOnTheSampleCsv
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/chart.py
                   ${CMAKE_SOURCE_DIR}/tests/data/bench_sample.csv ${CMAKE_CURRENT_BINARY_DIR}/chart_sample.png)
  set_tests_properties(Chart.RunsOnTheSampleCsv PROPERTIES LABELS unit)
endif()

# Benchmarks (Google Benchmark; native builds, where Debian's package is).
# ctest runs each once, briefly, so they keep building and running; the
# figures come from running them by hand (see docs/methods.md).
find_package(benchmark QUIET)
# Not under the sanitizers: the driver's allocations at exit are not suppressed there.
if(benchmark_FOUND AND NOT CMAKE_CROSSCOMPILING AND NOT LUCENT_SANITIZE)
  add_executable(cpu_bench bench/cpu_bench.cpp)
  target_link_libraries(cpu_bench PRIVATE lucent benchmark::benchmark)
  target_compile_definitions(cpu_bench PRIVATE LUCENT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_executable(frame_bench bench/frame_bench.cpp)
  target_link_libraries(frame_bench PRIVATE lucent benchmark::benchmark)
  target_compile_definitions(frame_bench PRIVATE LUCENT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_executable(soak bench/soak.cpp)
  target_link_libraries(soak PRIVATE lucent)
  target_compile_definitions(soak PRIVATE LUCENT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME Bench.SoakRuns COMMAND soak --frames 2000)
  add_test(NAME Bench.CpuRuns COMMAND cpu_bench --benchmark_min_time=0.001
           --benchmark_filter=BM_Plan/1000/64|BM_ParseScene|BM_GenerateLightMap/16|BM_TexgenSetup)
  add_test(NAME Bench.FramesRun COMMAND frame_bench --benchmark_min_time=0.001
           --benchmark_filter=goal_room_static)
  set_tests_properties(Bench.CpuRuns Bench.FramesRun Bench.SoakRuns PROPERTIES LABELS bench TIMEOUT 300)
endif()
