# The one source of the vertex and fragment stages (docs/design.md §3). The GL back
# end loads the .glsl files as text; the CPU back end #includes them after the
# C++ prelude in glsl_cpu.h. Header-only: an INTERFACE target.
add_library(turf_shaders INTERFACE)
target_include_directories(turf_shaders INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_shaders INTERFACE glm::glm)
# The shader code compiles into whoever includes it (the installed headers
# too): no contraction of a*b+c into an FMA, or the bits differ from GL's.
# -Wno-psabi: the wide oracle's lane vectors (shaders/lanes.h, up to 64
# bytes) make GCC note that passing them by value differs with AVX; every function
# that takes them is inline in one translation unit, so no ABI is crossed.
target_compile_options(turf_shaders INTERFACE -ffp-contract=off -Wno-psabi)
