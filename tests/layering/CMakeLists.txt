# rsms_layering_tests: the layering rule (ARCHITECTURE §3) on the real tree and on small trees that break it.
rsms_add_test(rsms_layering_tests SOURCES layering_test.cpp DEPS)
# Only this source names paths of the machine (an absolute path would miss ccache for every file of the test).
set_source_files_properties(layering_test.cpp PROPERTIES COMPILE_DEFINITIONS
  "RSMS_PYTHON=\"${Python3_EXECUTABLE}\";RSMS_CMAKE=\"${CMAKE_COMMAND}\";RSMS_SOURCE_ROOT=\"${PROJECT_SOURCE_DIR}\";RSMS_LAYERING_CHECKER=\"${PROJECT_SOURCE_DIR}/certification/tools/check_layering.py\";RSMS_LAYERING_CMAKE=\"${PROJECT_SOURCE_DIR}/cmake/RsmsLayering.cmake\"")
