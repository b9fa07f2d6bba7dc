# The fault campaign's judge (LLR-CMP-004) and `rsms campaign` as a process (LLR-CMP-002, LLR-CMP-005).
rsms_add_test(rsms_campaign_observer_tests SOURCES campaign_observer_test.cpp DEPS rsms_campaign)
rsms_add_test(rsms_campaign_cli_tests SOURCES campaign_cli_test.cpp DEPS)
add_dependencies(rsms_campaign_cli_tests rsms)
target_compile_definitions(rsms_campaign_cli_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
