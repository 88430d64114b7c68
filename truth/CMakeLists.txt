# truth: the full-geometry ground truth, a third renderer beside raster/ and
# gpu/: the bake's tile planted over the scene's terrain, traced with the
# bake's own light path. May include bake/ (tile, tracer, light path),
# scene/, btf/ and base/. Never raster/ or gpu/.
add_library(turf_truth ground_truth.cpp tile_truth.cpp truth_parts.cpp)
target_include_directories(turf_truth PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_truth PUBLIC turf_bake turf_scene PRIVATE embree TBB::tbb)
