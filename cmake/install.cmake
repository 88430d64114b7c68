# `cmake --install`: the turf binary, the libraries with their headers and
# shader sources, the built-in scenes, and a CMake package so that another
# project can run the oracle in its own tests:
#     find_package(turf REQUIRED)
#     target_link_libraries(mytest PRIVATE turf::raster)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(_turf_libs turf_base turf_shaders turf_btf turf_scene turf_bake turf_truth turf_raster)
if(TURF_BUILD_GL)
  list(APPEND _turf_libs turf_gpu turf_lab)
endif()
foreach(_t IN LISTS _turf_libs)
  string(REPLACE "turf_" "" _name ${_t})
  set_target_properties(${_t} PROPERTIES EXPORT_NAME ${_name})
endforeach()
install(TARGETS ${_turf_libs} EXPORT turfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/turf)
if(TARGET turf)
  install(TARGETS turf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(TARGET turf-replay)
  # Beside turf: `turf parity --kit` copies it into the kit.
  install(TARGETS turf-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
foreach(_dir base shaders btf scene bake truth raster gpu lab)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/turf/${_dir}
          FILES_MATCHING PATTERN "*.h" PATTERN "*.glsl")
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tests/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/turf/scenes
        FILES_MATCHING PATTERN "*.json")
# The scenes' grass.btf (../data/small.btf relative to them).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tests/data/small.btf DESTINATION ${CMAKE_INSTALL_DATADIR}/turf/data)
install(EXPORT turfTargets NAMESPACE turf:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/turf)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/turfConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/turfConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/turf PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/turfConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/turfConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/turfConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/turf)
