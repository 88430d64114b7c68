# Unit, property, golden-image and parity tests (GoogleTest under CTest).
include(GoogleTest)
function(turf_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${name} PRIVATE turf_test_support GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/.. DISCOVERY_TIMEOUT 60)
endfunction()

add_library(turf_test_support INTERFACE)
target_link_libraries(turf_test_support INTERFACE turf_bake turf_btf Eigen3::Eigen TBB::tbb)
target_compile_definitions(turf_test_support INTERFACE
  TURF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TURF_BINARY="$<TARGET_FILE:turf>")

turf_test(direction_weights_test)
turf_test(pca_test)
turf_test(asset_test)
turf_test(bake_config_test)
