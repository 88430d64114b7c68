# raster: the CPU oracle — rasterizer, vertex/fragment stage drivers over the
# shared shaders, trace. May include scene/, btf/ and shaders/ (never gpu/).
add_library(turf_raster framebuffer.cpp rasterizer.cpp renderer.cpp trace.cpp grass_lanes.cpp interval_grass.cpp)
target_include_directories(turf_raster PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_raster PUBLIC turf_scene turf_btf turf_shaders PRIVATE TBB::tbb)

# The wide fragment stage, one object per width from the one source
# (raster/wide_grass.h): 4 lanes for the build's own target; 8 lanes for
# AVX2 and 16 for AVX-512 where GCC builds for x86-64 (clang, which builds
# the sanitizer runs, compiles them for the baseline: the same bits,
# slower). Only grass_lanes.cpp calls into the 8- and 16-lane objects,
# after asking the CPU.
foreach(lanes 4 8 16)
  add_library(turf_wide_grass${lanes} OBJECT wide_grass.cpp)
  target_compile_definitions(turf_wide_grass${lanes} PRIVATE TURF_LANES=${lanes})
  target_include_directories(turf_wide_grass${lanes} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(turf_wide_grass${lanes} PRIVATE turf_scene turf_btf turf_shaders)
  target_sources(turf_raster PRIVATE $<TARGET_OBJECTS:turf_wide_grass${lanes}>)
endforeach()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # grass_lanes.cpp learns what the 8 and 16 lanes need from here, not from them.
  target_compile_definitions(turf_raster PRIVATE TURF_WIDTH8_ISA="x86-64-v3" TURF_WIDTH16_ISA="x86-64-v4")
  target_compile_options(turf_wide_grass8 PRIVATE -march=x86-64-v3)
  # GCC 12 warns inside its own avx512fintrin.h (_mm512_undefined_*, GCC bug
  # 105593); the 4-lane object compiles the same source with the warnings on.
  target_compile_options(turf_wide_grass16 PRIVATE -march=x86-64-v4 -Wno-uninitialized -Wno-maybe-uninitialized)
else()
  target_compile_definitions(turf_raster PRIVATE TURF_WIDTH8_ISA="" TURF_WIDTH16_ISA="")
endif()
