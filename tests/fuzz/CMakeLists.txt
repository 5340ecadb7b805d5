# libFuzzer targets (LUCENT_FUZZ, clang only; the "fuzz" preset, run by
# tools/fuzz.sh). The library is built with -fsanitize=fuzzer-no-link (and
# ASan + UBSan through LUCENT_SANITIZE); these link libFuzzer's main.
foreach(name fuzz_scene fuzz_drc fuzz_glb)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE lucent)
  target_compile_definitions(${name} PRIVATE LUCENT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
