# `mixsph plot`: PNG plots of runs' stats.csv, drawn by gnuplot (gnuplot-nox, scripts/setup.sh).
target_sources(mixsph_io PRIVATE ${PROJECT_SOURCE_DIR}/src/io/stats_reader.cpp)
target_sources(mixsph_app PRIVATE ${PROJECT_SOURCE_DIR}/app/plot_command.cpp)

if(MIXSPH_BUILD_TESTS)
  mixsph_test(test_plot unit ${PROJECT_SOURCE_DIR}/tests/test_plot.cpp)
  add_dependencies(test_plot mixsph)  # runs the program
endif()
