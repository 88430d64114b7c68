# btf: the shared data model (direction sets, triangulation, lookup grid,
# YCbCr, the asset format). Depends on nothing else of turf but shaders/.
add_library(turf_btf
  asset.cpp btf_textures.cpp direction_set.cpp direction_textures.cpp error.cpp files.cpp float_image.cpp
  image_metrics.cpp interrupt.cpp json_reader.cpp)
target_include_directories(turf_btf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(turf_btf PUBLIC turf_shaders glm::glm nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO)
