# libFuzzer targets (clang with -DTURF_FUZZ=ON; scripts/fuzz runs them).
foreach(target scene bake_config manifest exr obj)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${target} PRIVATE turf_scene turf_bake turf_btf)
  target_compile_definitions(fuzz_${target} PRIVATE TURF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
