rsms_add_test(rsms_cli_tests SOURCES cli_test.cpp DEPS)
add_dependencies(rsms_cli_tests rsms)
target_compile_definitions(rsms_cli_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>"
                           RSMS_VERSION="${PROJECT_VERSION}")
add_subdirectory(pai)
