# raster: the CPU oracle — rasterizer, vertex/fragment stage drivers over the
# shared shaders, trace. May include scene/, btf/ and shaders/ (never gpu/).
add_library(turf_raster framebuffer.cpp rasterizer.cpp renderer.cpp trace.cpp wide_grass.cpp interval_grass.cpp)
target_include_directories(turf_raster PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_raster PUBLIC turf_scene turf_btf turf_shaders PRIVATE TBB::tbb)
