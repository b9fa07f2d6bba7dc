rsms_add_test(rsms_failover_tests SOURCES failover_test.cpp DEPS rsms_platform_dds rsms_simulation rsms_rotor_model)
add_dependencies(rsms_failover_tests rsms)
target_compile_definitions(rsms_failover_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
