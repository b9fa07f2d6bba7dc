# Each component in its own process (issue 6 item 2): rsms acquisition --publish, rsms estimation, rsms health and
# rsms pai as four real processes on one DDS domain (LLR-PRC-001..003).
rsms_add_test(rsms_process_split_tests SOURCES process_split_test.cpp realtime_test.cpp DEPS)
add_dependencies(rsms_process_split_tests rsms)
target_compile_definitions(rsms_process_split_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
