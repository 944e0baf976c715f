# The Python module `mixsph` (python/mixsph_module.cpp, pybind11; docs/library.md), built into
# BUILD/python: PYTHONPATH=BUILD/python python3 -c "import mixsph". The libraries it links are
# compiled as position-independent code for it (CMakeLists.txt).

if(NOT MIXSPH_BUILD_PYTHON)
  return()
endif()
if(MIXSPH_SANITIZE)
  # A sanitized extension would need the sanitizers' runtime preloaded into python3.
  message(STATUS "MIXSPH_SANITIZE: the Python module is not built")
  return()
endif()
# Debian's python3-numpy and python3-pytest (scripts/setup.sh) belong to /usr/bin/python3:
# preferred to another python3 earlier on PATH (a pyenv's) unless Python_EXECUTABLE is given.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(mixsph_python MODULE ${PROJECT_SOURCE_DIR}/python/mixsph_module.cpp)
target_link_libraries(mixsph_python PRIVATE mixsph_library)
set_target_properties(mixsph_python PROPERTIES OUTPUT_NAME mixsph LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

if(MIXSPH_BUILD_TESTS)
  # pytest on tests/python: the arrays against the program's frames, dicts and overrides, errors.
  add_test(NAME PythonModule COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                     ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(PythonModule PROPERTIES LABELS unit
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MIXSPH_BINARY=$<TARGET_FILE:mixsph>;MIXSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")
endif()
