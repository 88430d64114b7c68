# gpu: the GLFW/OpenGL 4.5 back end over the same shader source. May include
# scene/, btf/ and shaders/ (never raster/).
add_library(turf_gpu gl_context.cpp gl_probe.cpp gl_program.cpp gl_renderer.cpp viewer.cpp)
target_include_directories(turf_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(turf_gpu PUBLIC turf_scene turf_btf PkgConfig::EPOXY glfw glm::glm)
target_compile_definitions(turf_gpu PRIVATE
  TURF_GL_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/glsl")
