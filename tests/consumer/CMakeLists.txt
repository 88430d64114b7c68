# A project of its own that uses an installed turf through find_package and
# renders a golden scene with the oracle (tests/CMakeLists.txt runs it as
# Install.ConsumerRendersAGoldenToTheBit).
cmake_minimum_required(VERSION 3.25)
project(turf_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# No flags of its own: what the oracle's bits need (-ffp-contract=off) comes
# with the imported targets.
find_package(turf REQUIRED)
add_executable(render_golden render_golden.cpp)
target_link_libraries(render_golden PRIVATE turf::raster)
