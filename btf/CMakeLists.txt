# btf: the shared data model (direction sets, triangulation, lookup grid,
# YCbCr, the asset format and its packing into shader textures).
# May include base/ and shaders/ only.
add_library(turf_btf asset.cpp btf_textures.cpp direction_set.cpp direction_textures.cpp)
target_include_directories(turf_btf PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_btf PUBLIC turf_base turf_shaders glm::glm nlohmann_json::nlohmann_json)
