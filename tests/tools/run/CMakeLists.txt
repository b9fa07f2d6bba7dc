rsms_add_test(rsms_run_tests SOURCES run_process_test.cpp DEPS)
add_dependencies(rsms_run_tests rsms)
target_compile_definitions(rsms_run_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
# The run configuration on its parameter table, against its docs table.
rsms_add_test(rsms_run_config_tests SOURCES run_config_test.cpp DEPS rsms_run)
target_compile_definitions(rsms_run_config_tests PRIVATE RSMS_RUN_DOCS="${PROJECT_SOURCE_DIR}/tools/docs/run.md")
