# app: the `turf` command line, a thin main over the libraries.
add_executable(turf main.cpp asset_cache.cpp bench.cpp explain.cpp study.cpp cli_bake.cpp cli_render.cpp parity.cpp)
target_include_directories(turf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(turf PRIVATE TURF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(turf PRIVATE turf_bake turf_raster turf_gpu turf_scene turf_btf CLI11::CLI11 TBB::tbb Eigen3::Eigen OpenImageIO::OpenImageIO)
