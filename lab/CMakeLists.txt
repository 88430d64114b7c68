# lab: the experiments as a library — study, explain, bench, parity — and the
# scene -> asset -> frame sequence every command repeats (asset_cache's
# loadFrame), and the built-in scenes (scene_library).
# The tests link it; app/ is a thin parser over it. May include everything
# below it (bake, truth, raster, gpu, scene, btf, base); the only library
# that sees both back ends.
add_library(turf_lab asset_cache.cpp bench.cpp budget.cpp explain.cpp parity.cpp scene_library.cpp study.cpp
  gnuplot.cpp pixel_verdict.cpp run.cpp uncompressed.cpp)
target_include_directories(turf_lab PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_lab PUBLIC turf_bake turf_truth turf_raster turf_gpu turf_scene turf_btf
  PRIVATE TBB::tbb Eigen3::Eigen OpenImageIO::OpenImageIO)

# The built-in scenes beside the binary (share/turf/scenes, as installed), so
# nothing reads the source tree at run time.
file(GLOB _turf_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/scenes/*.json)
set(_turf_scene_copies)
foreach(_s IN LISTS _turf_scenes)
  get_filename_component(_n ${_s} NAME)
  set(_dst ${CMAKE_BINARY_DIR}/share/turf/scenes/${_n})
  add_custom_command(OUTPUT ${_dst} COMMAND ${CMAKE_COMMAND} -E copy ${_s} ${_dst} DEPENDS ${_s})
  list(APPEND _turf_scene_copies ${_dst})
endforeach()
# Their grass.btf, ../data/small.btf, beside them too.
file(GLOB _turf_small_btf CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/small.btf/*)
foreach(_f IN LISTS _turf_small_btf)
  get_filename_component(_n ${_f} NAME)
  set(_dst ${CMAKE_BINARY_DIR}/share/turf/data/small.btf/${_n})
  add_custom_command(OUTPUT ${_dst} COMMAND ${CMAKE_COMMAND} -E copy ${_f} ${_dst} DEPENDS ${_f})
  list(APPEND _turf_scene_copies ${_dst})
endforeach()
add_custom_target(turf_scene_data ALL DEPENDS ${_turf_scene_copies})
add_dependencies(turf_lab turf_scene_data)
