find_package(GTest REQUIRED)
include(GoogleTest)

# Fast tests of one piece each (labels: unit), and simulations asserting physics
# (labels: physics). Slow scenarios are labelled slow and left out of the default run.
function(mixsph_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mixsph_io GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MIXSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MIXSPH_BINARY="$<TARGET_FILE:mixsph>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

mixsph_test(test_kernel unit test_kernel.cpp)
mixsph_test(test_neighbors unit test_neighbors.cpp)
