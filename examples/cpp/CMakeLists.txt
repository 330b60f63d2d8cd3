# A project of your own that uses an installed fingerforge (docs/cpp.md):
#   cmake --install build/release --prefix ~/opt/fingerforge
#   cmake -S examples/cpp -B build/consumer -DCMAKE_PREFIX_PATH=~/opt/fingerforge
#   cmake --build build/consumer && build/consumer/score_grasp && build/consumer/part_summary part.stl
#   build/consumer/design_job job.yaml out
cmake_minimum_required(VERSION 3.25)
project(fingerforge_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(fingerforge 0.1 REQUIRED COMPONENTS grasp part)

# One module's target: the grasp measures of three contacts.
add_executable(score_grasp score_grasp.cpp)
target_link_libraries(score_grasp PRIVATE fingerforge::grasp)

# The umbrella target: a part file loaded, checked and framed as a design run does it.
add_executable(part_summary part_summary.cpp ${FINGERFORGE_CONSUMER_EXTRA_SOURCES})
target_link_libraries(part_summary PRIVATE fingerforge::fingerforge)

# A design job through the library's pipeline (what `fingerforge design` runs).
add_executable(design_job design_job.cpp)
target_link_libraries(design_job PRIVATE fingerforge::fingerforge)
