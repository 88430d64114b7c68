# gpu: the GLFW/OpenGL 4.5 back end over the same shader source. May include
# scene/, btf/, base/ and shaders/ (never raster/). The GLSL of shaders/ and
# gpu/glsl/ is compiled into the library (cmake/embed_shaders.cmake), so the
# binaries never read the source tree.
file(GLOB _turf_glsl CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl ${CMAKE_CURRENT_SOURCE_DIR}/glsl/*)
string(REPLACE ";" "|" _turf_glsl_arg "${_turf_glsl}")
set(_turf_embedded ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
add_custom_command(OUTPUT ${_turf_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_turf_embedded} "-DFILES=${_turf_glsl_arg}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${_turf_glsl} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding the GLSL sources" VERBATIM)
add_library(turf_gpu gl_context.cpp gl_probe.cpp gl_program.cpp gl_renderer.cpp viewer.cpp ${_turf_embedded})
target_include_directories(turf_gpu PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_gpu PUBLIC turf_scene turf_btf PkgConfig::EPOXY glfw glm::glm)
