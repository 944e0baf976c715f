# The installed package: `cmake --install BUILD --prefix PREFIX` puts the libraries, the headers
# (PREFIX/include/mixsph, the layout of src/) and the program under PREFIX, and a CMake package
# with which another project writes
#
#   find_package(mixsph REQUIRED)
#   target_link_libraries(app PRIVATE mixsph::mixsph)
#
# mixsph::mixsph is the solver with its scenes, frame writers and preview renderer (what
# mixsph_io and mixsph_render hold); the command line (mixsph_app) and the experiments stay
# inside the program. examples/ builds against it (tests/test_package.sh).

include(CMakePackageConfigHelpers)

add_library(mixsph_library INTERFACE)
target_link_libraries(mixsph_library INTERFACE mixsph_io mixsph_render)
set_target_properties(mixsph_library PROPERTIES EXPORT_NAME mixsph)
add_library(mixsph::mixsph ALIAS mixsph_library)

set(mixsph_package_targets mixsph_library mixsph_options mixsph_core mixsph_neighbors mixsph_particles mixsph_geometry
                           mixsph_boundaries mixsph_transport mixsph_mixture mixsph_control mixsph_scene mixsph_io
                           mixsph_render)
install(TARGETS ${mixsph_package_targets} EXPORT mixsphTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mixsph)
install(TARGETS mixsph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The experiments are the program's (mixsph experiment), not the library's.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mixsph
        FILES_MATCHING PATTERN "*.hpp" PATTERN "experiments" EXCLUDE)

set(mixsph_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/mixsph)
install(EXPORT mixsphTargets NAMESPACE mixsph:: FILE mixsphTargets.cmake DESTINATION ${mixsph_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mixsphConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/generated/mixsphConfig.cmake INSTALL_DESTINATION ${mixsph_cmake_dir})
# Another minor version may change the API (0.x).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/generated/mixsphConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/generated/mixsphConfig.cmake
              ${PROJECT_BINARY_DIR}/generated/mixsphConfigVersion.cmake DESTINATION ${mixsph_cmake_dir})

if(MIXSPH_BUILD_TESTS AND NOT MIXSPH_SANITIZE)
  # (A sanitized build's libraries need the sanitizers' runtime linked into the example.)
  # Installs this build into a folder of the build tree, builds examples/ against it with CMake
  # and checks that the example computes what the program does.
  add_test(NAME InstalledPackage
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/test_package.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE:mixsph> ${CMAKE_CXX_COMPILER})
  set_tests_properties(InstalledPackage PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
endif()
