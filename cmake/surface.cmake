# Surfaces of the phases (src/surface, `mixsph surface`): level sets and meshes with OpenVDB
# (Debian's libopenvdb-dev, whose FindOpenVDB.cmake lies in its cmake/OpenVDB folder). The
# surfaces are made from a run's PLY frames, as the renderer reads them.

list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB /usr/lib/cmake/OpenVDB
     /usr/local/lib/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

add_library(mixsph_surface STATIC ${PROJECT_SOURCE_DIR}/src/surface/phase_surface.cpp)
target_link_libraries(mixsph_surface PUBLIC mixsph_render PRIVATE OpenVDB::openvdb)

target_sources(mixsph_app PRIVATE ${PROJECT_SOURCE_DIR}/app/surface_command.cpp)
target_link_libraries(mixsph_app PUBLIC mixsph_surface)

if(MIXSPH_BUILD_TESTS)
  mixsph_test(test_surface unit ${PROJECT_SOURCE_DIR}/tests/test_surface.cpp)
  target_link_libraries(test_surface PRIVATE OpenVDB::openvdb)  # reads the written grids back
  add_dependencies(test_surface mixsph)                           # runs the program
endif()
