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
add_library(turf_gpu egl_headless.cpp gl_context.cpp gl_objects.cpp gl_probe.cpp gl_program.cpp gl_renderer.cpp
  replay_frame.cpp replay_job.cpp replay_kit.cpp replay_kit_write.cpp viewer.cpp ${_turf_embedded})
target_include_directories(turf_gpu PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/turf>)
target_link_libraries(turf_gpu PUBLIC turf_scene turf_btf PkgConfig::EPOXY glfw glm::glm ${CMAKE_DL_LIBS})

# turf-replay, the replay kit's runner (docs/parity.md): built to run on a
# machine with nothing but a GL driver. The same job, kit and EGL code as
# turf, with its own GL loader instead of libepoxy; static libstdc++ and
# libgcc; libEGL.so.1 opened at run time. Needs the C library alone
# (tests/kit_test.sh checks its ldd).
# It draws a kit's whole frame with turf's own GL renderer (the pipeline
# verdict), so that renderer's files and the one scene/ function it calls
# beyond the Frame's fields are compiled in too.
add_executable(turf-replay replay_main.cpp egl_headless.cpp gl_loader.cpp gl_objects.cpp replay_job.cpp
  replay_kit.cpp gl_program.cpp gl_renderer.cpp replay_frame.cpp ${_turf_embedded}
  ${PROJECT_SOURCE_DIR}/scene/sample_pass.cpp ${PROJECT_SOURCE_DIR}/scene/pixel_samples.cpp)
target_compile_definitions(turf-replay PRIVATE TURF_OWN_GL_LOADER=1)
target_include_directories(turf-replay PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(turf-replay PRIVATE nlohmann_json::nlohmann_json glm::glm ${CMAKE_DL_LIBS})
if(NOT TURF_SANITIZE)
  target_link_options(turf-replay PRIVATE -static-libstdc++ -static-libgcc $<$<CONFIG:Release>:-s>)
  # The two glibc functions newer than 2.34 that the static runtime calls.
  target_sources(turf-replay PRIVATE replay_glibc.cpp)
endif()
# turf parity --kit copies the runner from beside turf.
add_dependencies(turf_gpu turf-replay)
