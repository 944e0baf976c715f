# The experiments of docs/validation.md (`mixsph experiment`): the paper's comparisons and the
# analytic checks, each leaving CSV, PNG plots (gnuplot) and a report.
add_library(mixsph_experiments STATIC ${PROJECT_SOURCE_DIR}/src/experiments/experiments.cpp
                                      ${PROJECT_SOURCE_DIR}/src/experiments/experiment_support.cpp
                                      ${PROJECT_SOURCE_DIR}/src/experiments/validation.cpp
                                      ${PROJECT_SOURCE_DIR}/src/experiments/walls.cpp
                                      ${PROJECT_SOURCE_DIR}/src/experiments/mixing.cpp
                                      ${PROJECT_SOURCE_DIR}/src/experiments/control.cpp)
target_link_libraries(mixsph_experiments PUBLIC mixsph_io mixsph_render)

target_sources(mixsph_app PRIVATE ${PROJECT_SOURCE_DIR}/app/experiment_command.cpp)
target_compile_definitions(mixsph_app PRIVATE MIXSPH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
target_link_libraries(mixsph_app PUBLIC mixsph_experiments)

if(MIXSPH_BUILD_TESTS)
  mixsph_test(test_validation physics ${PROJECT_SOURCE_DIR}/tests/test_validation.cpp)
  mixsph_test(test_mixing physics ${PROJECT_SOURCE_DIR}/tests/test_mixing.cpp)
  mixsph_test(test_control_scenes physics ${PROJECT_SOURCE_DIR}/tests/test_control_scenes.cpp)
endif()
