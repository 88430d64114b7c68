# base: what every part of turf leans on and that knows nothing of a BTF —
# user errors, files and checksums, float images (EXR/PNG), strict JSON
# reading, interruption, keyed randomness, denormals, progress, image metrics, shards,
# the statistics quoted beside a measurement.
# May include third-party libraries only.
add_library(turf_base error.cpp files.cpp float_image.cpp image_metrics.cpp interrupt.cpp json_reader.cpp
  measure.cpp picture_text.cpp shard.cpp)
target_include_directories(turf_base PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_base PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE OpenImageIO::OpenImageIO)
