# The scripts for the tools of the field (scripts/blender_import.py, scripts/paraview_view.py),
# tested in Blender and ParaView themselves where they are installed (scripts/setup.sh
# --viewers); ctest reports them skipped otherwise. Not under the sanitizers: the tools are not
# ours, and the sanitized program's part is the short run every other test makes.
if(MIXSPH_BUILD_TESTS AND NOT MIXSPH_SANITIZE)
  foreach(tool blender paraview)
    if(tool STREQUAL "blender")
      set(name BlenderImport)
    else()
      set(name ParaViewView)
    endif()
    add_test(NAME ${name} COMMAND bash ${PROJECT_SOURCE_DIR}/tests/test_viewers.sh ${tool} $<TARGET_FILE:mixsph>
                                  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/viewers-${tool})
    set_tests_properties(${name} PROPERTIES LABELS unit SKIP_RETURN_CODE 77 ENVIRONMENT OMP_NUM_THREADS=1)
  endforeach()
endif()
