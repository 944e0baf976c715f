# VTK XML frames (.vtu) and their ParaView time series (.pvd).
target_sources(mixsph_io PRIVATE ${PROJECT_SOURCE_DIR}/src/io/vtu_writer.cpp ${PROJECT_SOURCE_DIR}/src/io/pvd_writer.cpp)

if(MIXSPH_BUILD_TESTS)
  # Reads the frames back with VTK's Python modules (python3-vtk9, scripts/setup.sh).
  mixsph_test(test_vtu unit ${PROJECT_SOURCE_DIR}/tests/test_vtu.cpp)
  add_dependencies(test_vtu mixsph)  # runs the program with --format
endif()
