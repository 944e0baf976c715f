# The preview renderer (src/render): run folders to PNG images, `mixsph render`, and
# `mixsph run --render`.
find_package(PNG REQUIRED)

add_library(mixsph_render STATIC
            ${PROJECT_SOURCE_DIR}/src/render/camera.cpp ${PROJECT_SOURCE_DIR}/src/render/frame_reader.cpp
            ${PROJECT_SOURCE_DIR}/src/render/image.cpp ${PROJECT_SOURCE_DIR}/src/render/png_writer.cpp
            ${PROJECT_SOURCE_DIR}/src/render/rasterizer.cpp ${PROJECT_SOURCE_DIR}/src/render/render_run.cpp
            ${PROJECT_SOURCE_DIR}/src/render/render_settings.cpp)
target_link_libraries(mixsph_render PUBLIC mixsph_io PRIVATE PNG::PNG)

target_sources(mixsph_app PRIVATE ${PROJECT_SOURCE_DIR}/app/render_command.cpp)
target_link_libraries(mixsph_app PUBLIC mixsph_render)

if(MIXSPH_BUILD_TESTS)
  mixsph_test(test_render unit ${PROJECT_SOURCE_DIR}/tests/test_render.cpp)
  # Reads the written PNGs back, and runs the program.
  target_link_libraries(test_render PRIVATE PNG::PNG)
  add_dependencies(test_render mixsph)
endif()
