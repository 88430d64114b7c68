# app: the `turf` command line, a thin main over lab/ and the libraries:
# parse, call, report.
add_executable(turf main.cpp cli_bake.cpp cli_render.cpp cli_parity.cpp cli_truth.cpp cli_lab.cpp cli_compare.cpp)
target_link_libraries(turf PRIVATE turf_lab CLI11::CLI11 TBB::tbb)
target_compile_definitions(turf PRIVATE TURF_VERSION="${PROJECT_VERSION}")
