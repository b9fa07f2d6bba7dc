rsms_add_test(rsms_run_tests SOURCES run_process_test.cpp DEPS)
add_dependencies(rsms_run_tests rsms)
target_compile_definitions(rsms_run_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
# The run configuration on its parameter table, against its docs table.
rsms_add_test(rsms_run_config_tests SOURCES run_config_test.cpp DEPS rsms_run)
target_compile_definitions(rsms_run_config_tests PRIVATE RSMS_RUN_DOCS="${PROJECT_SOURCE_DIR}/tools/docs/run.md")
# rsms run's RotorState at a real subscriber, against the rig's truth (issue 18).
rsms_add_test(rsms_run_rotor_state_tests SOURCES run_rotor_state_test.cpp DEPS rsms_platform_dds rsms_idl rsms_rotor_model)
add_dependencies(rsms_run_rotor_state_tests rsms)
target_compile_definitions(rsms_run_rotor_state_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
# The rig's rotor of B blades (issue 18 item 2).
rsms_add_test(rsms_rotor_blades_tests SOURCES rotor_blades_test.cpp DEPS rsms_rotor_blades rsms_rotor_state)
