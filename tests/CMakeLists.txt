find_package(GTest REQUIRED)
include(GoogleTest)

# Fast tests of one piece each (labels: unit), and simulations asserting physics
# (labels: physics). Slow scenarios are labelled slow and left out of the default run.
function(mixsph_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mixsph_io GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MIXSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MIXSPH_BINARY="$<TARGET_FILE:mixsph>")
  # One thread per test: ctest runs tests side by side, and OpenMP threads that outnumber the
  # cores spin in each other's way. (Tests that compare thread counts ask for threads explicitly.)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
endfunction()

mixsph_test(test_kernel unit test_kernel.cpp)
mixsph_test(test_neighbors unit test_neighbors.cpp)
mixsph_test(test_forces unit test_forces.cpp)
mixsph_test(test_transport unit test_transport.cpp)
mixsph_test(test_drag unit test_drag.cpp)
mixsph_test(test_physics physics test_physics.cpp)
mixsph_test(test_scene unit test_scene.cpp)
mixsph_test(test_cli unit test_cli.cpp)
add_dependencies(test_cli mixsph)
mixsph_test(test_output unit test_output.cpp)
