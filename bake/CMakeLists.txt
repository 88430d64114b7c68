# bake: tile geometry, Embree acquisition, PCA compression -> a btf asset.
# May include btf/ and base/. Never scene/, raster/ or gpu/.
add_library(turf_bake acquisition.cpp bake.cpp bake_config.cpp pca.cpp tile.cpp tile_tracer.cpp view_file.cpp)
target_include_directories(turf_bake PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_bake PUBLIC turf_btf PRIVATE embree Eigen3::Eigen TBB::tbb)
