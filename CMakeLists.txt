cmake_minimum_required(VERSION 3.25)
project(lucent VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(LUCENT_BUILD_TESTS "Build the test suite" ON)
option(LUCENT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LUCENT_WERROR "Treat warnings as errors" OFF)
option(LUCENT_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; see tools/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
# GCC 12's -Wrestrict misfires on std::string concatenation at -O2 (GCC bug
# 105651, fixed in 13): seen on armhf in platform/ and tests/.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(LUCENT_WERROR)
  add_compile_options(-Werror)
endif()
if(LUCENT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LUCENT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LUCENT_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  # Coverage instrumentation for the whole library; the targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(glm REQUIRED)
find_package(CLI11 REQUIRED)
find_package(draco REQUIRED)
# tinygltf's header only (see assets/tinygltf_impl.cpp).
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# Display backends beside surfaceless, each where its libraries are found
# (LUCENT_X11, LUCENT_WAYLAND, LUCENT_KMS: AUTO, ON to require, OFF).
set(LUCENT_X11 AUTO CACHE STRING "X11 window backend: AUTO, ON or OFF")
set(LUCENT_WAYLAND AUTO CACHE STRING "Wayland (xdg-shell) backend: AUTO, ON or OFF")
set(LUCENT_KMS AUTO CACHE STRING "GBM/KMS backend: AUTO, ON or OFF")
set(LUCENT_BACKEND_SOURCES "")
set(LUCENT_BACKEND_LIBS "")
set(LUCENT_BACKEND_DEFS "")
set(LUCENT_BACKENDS surfaceless)
set(LUCENT_PC_REQUIRES "")
function(lucent_backend_req var name)
  if("${${var}}" STREQUAL "ON")
    message(FATAL_ERROR "${var}=ON but ${name} was not found")
  endif()
endfunction()
if(NOT LUCENT_X11 STREQUAL "OFF")
  pkg_check_modules(X11 IMPORTED_TARGET x11)
  if(X11_FOUND)
    list(APPEND LUCENT_BACKEND_SOURCES platform/x11_display.cpp)
    list(APPEND LUCENT_BACKEND_LIBS PkgConfig::X11)
    list(APPEND LUCENT_BACKEND_DEFS LUCENT_HAVE_X11)
    list(APPEND LUCENT_BACKENDS x11)
    string(APPEND LUCENT_PC_REQUIRES " x11")
  else()
    lucent_backend_req(LUCENT_X11 "x11 (libx11-dev)")
  endif()
endif()
if(NOT LUCENT_WAYLAND STREQUAL "OFF")
  # xkbcommon: the keyboard's keymap, which the compositor sends (view's keys).
  pkg_check_modules(WAYLAND IMPORTED_TARGET wayland-client wayland-egl xkbcommon)
  pkg_get_variable(WAYLAND_PROTOCOLS_DIR wayland-protocols pkgdatadir)
  # The scanner runs on the build machine (cross builds too).
  find_program(WAYLAND_SCANNER wayland-scanner)
  if(WAYLAND_FOUND AND WAYLAND_SCANNER AND WAYLAND_PROTOCOLS_DIR)
    set(xdg_xml ${WAYLAND_PROTOCOLS_DIR}/stable/xdg-shell/xdg-shell.xml)
    set(gen ${CMAKE_BINARY_DIR}/generated)
    add_custom_command(OUTPUT ${gen}/xdg-shell-client-protocol.h ${gen}/xdg-shell-protocol.c
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
      COMMAND ${WAYLAND_SCANNER} client-header ${xdg_xml} ${gen}/xdg-shell-client-protocol.h
      COMMAND ${WAYLAND_SCANNER} private-code ${xdg_xml} ${gen}/xdg-shell-protocol.c
      DEPENDS ${xdg_xml} VERBATIM)
    list(APPEND LUCENT_BACKEND_SOURCES platform/wayland_display.cpp ${gen}/xdg-shell-protocol.c
                                       ${gen}/xdg-shell-client-protocol.h)
    list(APPEND LUCENT_BACKEND_LIBS PkgConfig::WAYLAND)
    list(APPEND LUCENT_BACKEND_DEFS LUCENT_HAVE_WAYLAND)
    list(APPEND LUCENT_BACKENDS wayland)
    string(APPEND LUCENT_PC_REQUIRES " wayland-client wayland-egl xkbcommon")
  else()
    lucent_backend_req(LUCENT_WAYLAND "wayland-client, wayland-egl, xkbcommon, wayland-protocols and wayland-scanner")
  endif()
endif()
if(NOT LUCENT_KMS STREQUAL "OFF")
  pkg_check_modules(KMS IMPORTED_TARGET gbm libdrm)
  if(KMS_FOUND)
    list(APPEND LUCENT_BACKEND_SOURCES platform/kms_display.cpp)
    list(APPEND LUCENT_BACKEND_LIBS PkgConfig::KMS)
    list(APPEND LUCENT_BACKEND_DEFS LUCENT_HAVE_KMS)
    list(APPEND LUCENT_BACKENDS kms)
    string(APPEND LUCENT_PC_REQUIRES " gbm libdrm")
  else()
    lucent_backend_req(LUCENT_KMS "gbm and libdrm (libgbm-dev, libdrm-dev)")
  endif()
endif()
message(STATUS "lucent display backends: ${LUCENT_BACKENDS}")

include(cmake/EmbedShaders.cmake)
file(GLOB LUCENT_SHADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/gl/shaders/*.glsl)
lucent_embed_shaders(${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp ${LUCENT_SHADERS})

# The layers (docs/architecture.md, "Layers"), each a library of its own
# with only the dependencies it may have; tools/check_layers.py (a unit
# test) holds every include to the layers' direction. They are object
# libraries: `lucent`, the one installed archive, is made of all of them.
add_library(lucent_layer INTERFACE)  # what every layer shares: the root include path, GLM
target_include_directories(lucent_layer INTERFACE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(lucent_layer INTERFACE glm::glm)
target_compile_definitions(lucent_layer INTERFACE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)

# platform: EGL displays, the GL loader and extensions, the capability probe.
add_library(lucent_platform OBJECT
  platform/caps.cpp platform/display.cpp platform/egl_display.cpp platform/egl_surfaceless.cpp
  ${LUCENT_BACKEND_SOURCES}
  platform/gl_context.cpp platform/gl_alloc.cpp platform/gl_debug.cpp platform/gl_ext.cpp
  platform/environment.cpp platform/gl_label.cpp)
target_link_libraries(lucent_platform PRIVATE lucent_layer PkgConfig::EGL PkgConfig::GLESV2 ${LUCENT_BACKEND_LIBS})
target_compile_definitions(lucent_platform PRIVATE ${LUCENT_BACKEND_DEFS})
target_include_directories(lucent_platform PRIVATE ${CMAKE_BINARY_DIR}/generated)  # wayland protocols
# model: scene, camera, image (pure CPU).
add_library(lucent_model OBJECT model/camera.cpp model/image.cpp model/scene.cpp model/surface_geometry.cpp)
target_link_libraries(lucent_model PRIVATE lucent_layer)
# lighting: light-map math, texgen, shapes' math, evaluator, metrics, the
# method table, per-frame scene data, the planner (pure CPU, no GL).
add_library(lucent_lighting OBJECT
  lighting/evaluator.cpp lighting/image_metrics.cpp lighting/light_math.cpp lighting/light_shapes_math.cpp
  lighting/method.cpp lighting/planner.cpp lighting/box_sums.cpp lighting/scene_frame.cpp lighting/texgen.cpp)
target_link_libraries(lucent_lighting PRIVATE lucent_layer lucent_model)
# The planner's per-pair loops take square roots and divide, then select:
# without errno to set or floating-point traps to keep, a compiler runs them
# in vector lanes (nothing here reads errno or the exception flags; results
# are IEEE's either way).
target_compile_options(lucent_lighting PRIVATE -fno-math-errno -fno-trapping-math)
# gl: state cache, GL names, shaders and the program table, targets, the map
# and shape caches.
add_library(lucent_gl OBJECT
  gl/light_map.cpp gl/light_shapes.cpp gl/program_table.cpp gl/render_target.cpp gl/shader.cpp
  gl/state_cache.cpp ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp)
target_link_libraries(lucent_gl PRIVATE lucent_layer lucent_lighting lucent_model lucent_platform
                      PkgConfig::GLESV2)
# methods: render/methods/, one unit per method or family, the frame
# context they draw through and the light maps' and shapes' uses they share.
add_library(lucent_methods OBJECT
  render/methods/accumulate.cpp render/methods/frame_context.cpp render/methods/light_resources.cpp
  render/methods/map_lights.cpp render/methods/method_unit.cpp render/methods/modulate.cpp
  render/methods/planned.cpp render/methods/reference.cpp render/methods/unlit.cpp render/methods/vertex.cpp)
target_link_libraries(lucent_methods PRIVATE lucent_layer lucent_gl lucent_lighting lucent_model lucent_platform
                      PkgConfig::GLESV2)
# render: the Renderer and its frame loop, over the methods.
add_library(lucent_render OBJECT render/renderer.cpp)
target_link_libraries(lucent_render PRIVATE lucent_layer lucent_methods lucent_gl lucent_lighting lucent_model
                      lucent_platform PkgConfig::GLESV2)
# assets: scene files, glTF + Draco, .drc, PNG/JPEG (no GL).
add_library(lucent_assets OBJECT
  assets/draco_file.cpp assets/file_bytes.cpp assets/gltf_file.cpp assets/image_file.cpp assets/mesh.cpp
  assets/png.cpp assets/profile_file.cpp assets/scene_file.cpp assets/tinygltf_impl.cpp)
target_link_libraries(lucent_assets PRIVATE lucent_layer lucent_model PNG::PNG draco::draco
                      nlohmann_json::nlohmann_json PkgConfig::STB)
target_include_directories(lucent_assets PRIVATE ${TINYGLTF_INCLUDE_DIR})
# Third-party code: its warnings are not ours to fix.
set_source_files_properties(assets/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
# api: View, over all of them.
add_library(lucent_api OBJECT api/view.cpp)
target_link_libraries(lucent_api PRIVATE lucent_layer lucent_assets lucent_render lucent_gl lucent_lighting
                      lucent_model lucent_platform PkgConfig::EGL PkgConfig::GLESV2)
target_compile_definitions(lucent_api PRIVATE LUCENT_VERSION="${PROJECT_VERSION}")

add_library(lucent STATIC
  $<TARGET_OBJECTS:lucent_platform> $<TARGET_OBJECTS:lucent_model> $<TARGET_OBJECTS:lucent_lighting>
  $<TARGET_OBJECTS:lucent_gl> $<TARGET_OBJECTS:lucent_methods> $<TARGET_OBJECTS:lucent_render>
  $<TARGET_OBJECTS:lucent_assets>
  $<TARGET_OBJECTS:lucent_api>)
# Inside the build every folder is reachable from the root; installed, only
# include/ (lucent/lucent.hpp and lucent/result.hpp) is.
target_include_directories(lucent PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Header-only dependencies stay out of the installed link interface.
target_link_libraries(lucent PUBLIC PkgConfig::EGL PkgConfig::GLESV2 glm::glm
                      PRIVATE PNG::PNG draco::draco ${LUCENT_BACKEND_LIBS})
# GLM's experimental extensions (gtx) and radians everywhere.
target_compile_definitions(lucent PUBLIC GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)

# The random scene corpus (docs/corpus.md) and its scoring: the sweep and the
# differential test share it.
add_library(lucent_corpus STATIC tools/corpus/scene_corpus.cpp tools/corpus/corpus_score.cpp)
target_link_libraries(lucent_corpus PUBLIC lucent PRIVATE nlohmann_json::nlohmann_json)

add_executable(lucent_cli tools/lucent/main.cpp tools/lucent/bench.cpp tools/lucent/calibrate.cpp tools/lucent/kiosk.cpp
               tools/lucent/stability.cpp tools/lucent/corpus_sweep.cpp tools/lucent/frame_stats.cpp
               tools/lucent/usage.cpp tools/lucent/view.cpp)
set_target_properties(lucent_cli PROPERTIES OUTPUT_NAME lucent)
target_compile_definitions(lucent_cli PRIVATE LUCENT_CHART_SCRIPT="${CMAKE_SOURCE_DIR}/tools/chart.py")
target_link_libraries(lucent_cli PRIVATE lucent lucent_corpus CLI11::CLI11 nlohmann_json::nlohmann_json)

# cmake --install: the library, its headers, lucentConfig.cmake and its
# version file, lucent.pc and the lucent command.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS lucent EXPORT lucentTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS lucent_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/lucent DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES tools/chart.py tools/bench_csv.py tools/corpus_chart.py DESTINATION ${CMAKE_INSTALL_DATADIR}/lucent)
install(EXPORT lucentTargets NAMESPACE lucent:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lucent)
configure_package_config_file(cmake/lucentConfig.cmake.in ${CMAKE_BINARY_DIR}/lucentConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lucent)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/lucentConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/lucentConfig.cmake ${CMAKE_BINARY_DIR}/lucentConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lucent)
file(RELATIVE_PATH LUCENT_PC_TO_PREFIX /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)
configure_file(cmake/lucent.pc.in ${CMAKE_BINARY_DIR}/lucent.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/lucent.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(LUCENT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LUCENT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
