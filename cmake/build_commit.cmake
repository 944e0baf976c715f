# Run at every build (not only at configure time): writes the source's `git describe` into
# OUT, touching the file only when it changed, so a run records the commit it was built from.
cmake_minimum_required(VERSION 3.22)  # the project's policies, in script mode too
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE MIXSPH_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MIXSPH_GIT_DESCRIBE)
  set(MIXSPH_GIT_DESCRIBE "unknown")
endif()
file(CONFIGURE OUTPUT ${OUT} @ONLY
     CONTENT "namespace mixsph::build {\nconst char* commit() { return \"@MIXSPH_GIT_DESCRIBE@\"; }\n}  // namespace mixsph::build\n")
