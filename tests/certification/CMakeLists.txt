# The tag probe is a plain gtest program (not registered with CTest): requirement_tag_test runs it.
add_executable(rsms_tag_probe tag_probe.cpp)
target_link_libraries(rsms_tag_probe PRIVATE rsms_test_support GTest::gtest_main rsms_project_options)

rsms_add_test(rsms_certification_tests SOURCES requirement_tag_test.cpp requirement_checker_test.cpp
              trace_tool_test.cpp mcdc_only_test.cpp tag_claims_test.cpp DEPS)
add_dependencies(rsms_certification_tests rsms_tag_probe)
target_compile_definitions(rsms_certification_tests PRIVATE
  RSMS_TAG_PROBE_PATH="$<TARGET_FILE:rsms_tag_probe>"
  RSMS_CHECKER_PATH="${PROJECT_SOURCE_DIR}/certification/tools/check_requirements.py"
  RSMS_TRACE_TOOL_PATH="${PROJECT_SOURCE_DIR}/certification/tools/trace_matrix.py"
  RSMS_MAKE_PACKAGE_PATH="${PROJECT_SOURCE_DIR}/certification/tools/make_package.py"
  RSMS_TAG_CLAIMS_PATH="${PROJECT_SOURCE_DIR}/certification/tools/check_tag_claims.py"
  RSMS_PYTHON="${Python3_EXECUTABLE}")

# The figure checker (check_figures.py): on small trees, each a git repository, and on the real tree.
find_package(Git REQUIRED)
rsms_add_test(rsms_figure_checker_tests SOURCES figure_checker_test.cpp DEPS)
target_compile_definitions(rsms_figure_checker_tests PRIVATE
  RSMS_FIGURE_CHECKER_PATH="${PROJECT_SOURCE_DIR}/certification/tools/check_figures.py"
  RSMS_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
  RSMS_SUMMARIZE_PATH="${PROJECT_SOURCE_DIR}/bench/summarize.py"
  RSMS_GIT="${GIT_EXECUTABLE}"
  RSMS_PYTHON="${Python3_EXECUTABLE}")

# The test command's results file (scripts/run_results.py) from outputs made here (LLR-CERT-021).
rsms_add_test(rsms_run_results_tests SOURCES run_results_test.cpp DEPS)
target_compile_definitions(rsms_run_results_tests PRIVATE
  RSMS_RUN_RESULTS_PATH="${PROJECT_SOURCE_DIR}/scripts/run_results.py"
  RSMS_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
  RSMS_GIT="${GIT_EXECUTABLE}"
  RSMS_PYTHON="${Python3_EXECUTABLE}")
