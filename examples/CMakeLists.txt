# A program of one's own on the installed mixsph: configure with the install prefix on the
# search path,
#
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/mixsph/is/installed
#   cmake --build build-examples
#   build-examples/step_scene scenes/transport_small.json 200
cmake_minimum_required(VERSION 3.22)
project(mixsph_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(mixsph 0.1 REQUIRED)

add_executable(step_scene step_scene.cpp)
target_link_libraries(step_scene PRIVATE mixsph::mixsph)
