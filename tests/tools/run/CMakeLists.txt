rsms_add_test(rsms_run_tests SOURCES run_process_test.cpp DEPS)
add_dependencies(rsms_run_tests rsms)
target_compile_definitions(rsms_run_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
