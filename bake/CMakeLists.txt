# bake: tile geometry, Embree acquisition, PCA compression -> a btf asset.
# May include btf/ and scene/ (the ground truth traces a scene).
add_library(turf_bake acquisition.cpp bake.cpp bake_config.cpp ground_truth.cpp pca.cpp tile.cpp
  tile_tracer.cpp)
target_include_directories(turf_bake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(turf_bake PUBLIC turf_btf turf_scene PRIVATE embree Eigen3::Eigen TBB::tbb)
