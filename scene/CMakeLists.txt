# scene: the scene file, terrain, occluders, camera, effect planning.
# May include btf/ only.
add_library(turf_scene scene_file.cpp terrain.cpp occluders.cpp obj_loader.cpp
  effect_plan.cpp frame.cpp sample_pass.cpp geometry.cpp sun_shadow.cpp pixel_samples.cpp render_knobs.cpp)
target_include_directories(turf_scene PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_scene PUBLIC turf_btf glm::glm PRIVATE tinyobjloader::tinyobjloader)
