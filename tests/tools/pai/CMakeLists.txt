rsms_add_test(rsms_pai_tests SOURCES pai_model_test.cpp pai_process_test.cpp DEPS rsms_pai rsms_platform_dds)
add_dependencies(rsms_pai_tests rsms)
target_compile_definitions(rsms_pai_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
