# libFuzzer targets (clang only; scripts/fuzz.sh builds and runs them). The
# libraries are built with -fsanitize=fuzzer-no-link by the top-level
# CMakeLists when OPENKRASH_FUZZ is on; these programs link libFuzzer's main.
foreach(target model sweep curve)
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_link_libraries(fuzz_${target} PRIVATE openkrash_sched)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${target} PRIVATE OPENKRASH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
