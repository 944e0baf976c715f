cmake_minimum_required(VERSION 3.22)
project(mixsph VERSION 0.1.0 DESCRIPTION "Dynamic non-equilibrium mixture model for multiphase SPH" LANGUAGES CXX)

option(MIXSPH_NATIVE "Tune Release builds for the building machine (-march=native); OFF for a portable binary" ON)
option(MIXSPH_DOUBLE "Particle fields in double precision instead of float" OFF)
option(MIXSPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MIXSPH_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(MIXSPH_WERROR "Treat warnings as errors" OFF)
option(MIXSPH_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(MIXSPH_FUZZ "Build the libFuzzer target scene_fuzzer of the scene loader (Clang only; docs/fuzzing.md)" OFF)
option(MIXSPH_BUILD_PYTHON "Build the Python module mixsph (pybind11; docs/library.md)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The Python module is a shared library that holds the static ones: they are compiled as PIC.
# -fno-semantic-interposition (below) keeps calls within the libraries direct and inlinable.
if(MIXSPH_BUILD_PYTHON AND NOT MIXSPH_SANITIZE)  # no module under the sanitizers (cmake/python.cmake)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

# Options every target of the project shares. Warnings, tuning and sanitizers are the build's
# own (BUILD_INTERFACE); a program built against the installed package (cmake/package.cmake)
# gets only what the headers need: the precision, OpenMP and the include path.
add_library(mixsph_options INTERFACE)
set(mixsph_build_flags -Wall -Wextra -Wpedantic -Wshadow -Wno-sign-compare -Wno-missing-field-initializers)
if(MIXSPH_WERROR)
  list(APPEND mixsph_build_flags -Werror)
endif()
if(MIXSPH_NATIVE)
  list(APPEND mixsph_build_flags $<$<CONFIG:Release,RelWithDebInfo>:-march=native>)
endif()
if(MIXSPH_DOUBLE)
  target_compile_definitions(mixsph_options INTERFACE MIXSPH_DOUBLE)
endif()
if(MIXSPH_SANITIZE)
  # Undefined behaviour stops the program, as an address error does (scripts/test.sh --sanitize);
  # float-cast-overflow (a double out of an integer's range cast to it) is not in GCC's
  # `undefined`.
  list(APPEND mixsph_build_flags -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
       -fno-sanitize-recover=undefined,float-cast-overflow)
  target_link_options(mixsph_options INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined,float-cast-overflow>)
endif()
if(MIXSPH_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "MIXSPH_FUZZ needs Clang's libFuzzer (-DCMAKE_CXX_COMPILER=clang++): scene_fuzzer is not built")
elseif(MIXSPH_FUZZ)
  # Coverage for libFuzzer in all the project's code; the fuzzer's own link adds its main.
  list(APPEND mixsph_build_flags -fsanitize=fuzzer-no-link)
endif()
# sqrt without errno: lets the compiler emit the bare instruction in the neighbour loops.
list(APPEND mixsph_build_flags -fno-math-errno)
if(CMAKE_POSITION_INDEPENDENT_CODE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND mixsph_build_flags -fno-semantic-interposition)
endif()
target_compile_options(mixsph_options INTERFACE "$<BUILD_INTERFACE:${mixsph_build_flags}>")
target_link_libraries(mixsph_options INTERFACE OpenMP::OpenMP_CXX)
target_include_directories(mixsph_options INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mixsph>)

# What the build was made with, recorded beside every run. The commit is looked up at every
# build (cmake/build_commit.cmake), the rest when configuring.
set(MIXSPH_BUILD_COMMIT ${PROJECT_BINARY_DIR}/generated/build_commit.cpp)
add_custom_target(mixsph_build_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${MIXSPH_BUILD_COMMIT}
                          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
                  BYPRODUCTS ${MIXSPH_BUILD_COMMIT}
                  COMMENT "Recording the source's commit")
if(MIXSPH_DOUBLE)
  set(MIXSPH_PRECISION "double")
else()
  set(MIXSPH_PRECISION "float")
endif()
configure_file(src/core/build_info.cpp.in ${PROJECT_BINARY_DIR}/generated/build_info.cpp @ONLY)

# One library per module, in dependency order.
add_library(mixsph_core STATIC src/core/parallel.cpp ${PROJECT_BINARY_DIR}/generated/build_info.cpp
                               ${MIXSPH_BUILD_COMMIT})
target_link_libraries(mixsph_core PUBLIC mixsph_options)
add_dependencies(mixsph_core mixsph_build_commit)

add_library(mixsph_neighbors STATIC src/neighbors/cell_sort.cpp src/neighbors/neighbor_list.cpp)
target_link_libraries(mixsph_neighbors PUBLIC mixsph_core)
# The lists are counted and filled by different loops (scalar, vectorised, intrinsics); with
# fused multiply-adds in some and not others, a pair at distance h could be counted by one
# and not found by the other. Unfused, all compute |x_i - x_j|^2 to the same bits.
target_compile_options(mixsph_neighbors PRIVATE -ffp-contract=off)

add_library(mixsph_particles STATIC src/particles/field_store.cpp)
target_link_libraries(mixsph_particles PUBLIC mixsph_core)

# Shapes (primitives, solids of revolution, OBJ meshes) and their sampling into fluid lattices
# and wall shells. tinyobjloader stays inside (src/geometry/obj_file.cpp).
find_package(tinyobjloader REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
add_library(mixsph_geometry STATIC src/geometry/transform.cpp src/geometry/shape.cpp src/geometry/primitives.cpp
                                   src/geometry/transformed_shape.cpp src/geometry/revolution_shape.cpp
                                   src/geometry/obj_file.cpp src/geometry/mesh_topology.cpp
                                   src/geometry/triangle_bvh.cpp src/geometry/mesh_pseudonormals.cpp
                                   src/geometry/triangle_mesh.cpp src/geometry/lattice_fill.cpp
                                   src/geometry/shell_sampling.cpp)
target_link_libraries(mixsph_geometry PUBLIC mixsph_core PRIVATE tinyobjloader::tinyobjloader)

add_library(mixsph_boundaries STATIC src/boundaries/boundary_particles.cpp src/boundaries/particle_walls.cpp
                                     src/boundaries/wall_sampling.cpp src/boundaries/wall_motion.cpp
                                     src/boundaries/moving_walls.cpp)
target_link_libraries(mixsph_boundaries PUBLIC mixsph_neighbors)

add_library(mixsph_transport STATIC src/transport/phase_transport.cpp src/transport/lambda_correction.cpp
                                    src/transport/outflow_limiter.cpp src/transport/old_fix.cpp
                                    src/transport/momentum_carry.cpp)
target_link_libraries(mixsph_transport PUBLIC mixsph_neighbors mixsph_particles)

add_library(mixsph_mixture STATIC src/mixture/mixture_solver.cpp src/mixture/density_pressure.cpp
                                  src/mixture/pair_forces.cpp src/mixture/phase_velocities.cpp
                                  src/mixture/diagnostics.cpp src/mixture/fluid_sources.cpp
                                  src/mixture/phase_control.cpp src/mixture/pressure_solve.cpp
                                  src/mixture/incompressible_step.cpp)
target_link_libraries(mixsph_mixture PUBLIC mixsph_transport mixsph_boundaries mixsph_particles)

# Controls of individual phases (SPEC section 5): far field, control particles, image
# patterns, prescribed phase velocities, filters.
add_library(mixsph_control STATIC src/control/region.cpp src/control/pattern_field.cpp
                                  src/control/control_particles.cpp src/control/phase_controls.cpp)
target_link_libraries(mixsph_control PUBLIC mixsph_mixture mixsph_geometry PRIVATE PNG::PNG)

add_library(mixsph_scene STATIC src/scene/schema.cpp src/scene/scene_schema.cpp src/scene/scene_loader.cpp
                                src/scene/scene_builder.cpp src/scene/control_builder.cpp src/scene/initial_fluid.cpp)
target_link_libraries(mixsph_scene PUBLIC mixsph_mixture mixsph_control mixsph_geometry nlohmann_json::nlohmann_json)

add_library(mixsph_io STATIC src/io/gnuplot.cpp src/io/id_order.cpp src/io/ply_writer.cpp src/io/scene_bench.cpp src/io/stats_writer.cpp src/io/run_output.cpp src/io/simulation.cpp
                             src/io/atomic_file.cpp src/io/energy_watch.cpp src/io/checkpoint.cpp src/io/run_lock.cpp)
target_link_libraries(mixsph_io PUBLIC mixsph_scene PRIVATE ZLIB::ZLIB)

add_library(mixsph_app STATIC app/run_command.cpp app/bench_command.cpp app/scene_commands.cpp app/progress.cpp)
target_link_libraries(mixsph_app PUBLIC mixsph_io CLI11::CLI11)
target_include_directories(mixsph_app PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(mixsph app/main.cpp)
target_link_libraries(mixsph PRIVATE mixsph_app)
set_target_properties(mixsph PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(MIXSPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # A GoogleTest executable whose tests ctest runs with the given label (unit, physics, slow).
  # One thread per test: ctest runs tests side by side, and OpenMP threads that outnumber the
  # cores spin in each other's way. (Tests that compare thread counts ask for threads explicitly.)
  function(mixsph_test name label)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE mixsph_app GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(${name} PRIVATE MIXSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               MIXSPH_BINARY="$<TARGET_FILE:mixsph>")
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
  endfunction()
  add_subdirectory(tests)
endif()
if(MIXSPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MIXSPH_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # The scene loader and --set under libFuzzer (fuzz/scene_fuzzer.cpp; corpus: scenes/).
  add_executable(scene_fuzzer fuzz/scene_fuzzer.cpp)
  target_link_libraries(scene_fuzzer PRIVATE mixsph_scene)
  target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
endif()

# Beyond the solver, each part in its own file (sources, tests, links into the app): frame
# formats, the preview renderer, plots and the experiments.
include(cmake/output_formats.cmake)
include(cmake/render.cmake)
include(cmake/surface.cmake)
include(cmake/plot.cmake)
include(cmake/experiments.cmake)

# cmake --install: the library as a CMake package (find_package(mixsph), mixsph::mixsph), its
# headers and the program.
include(cmake/package.cmake)
include(cmake/python.cmake)
# Blender and ParaView reading the frames through scripts/.
include(cmake/viewers.cmake)
