rsms_add_test(rsms_health_tests SOURCES window_health_test.cpp writer_liveliness_test.cpp watchdog_parts_test.cpp
              monitors_test.cpp reason_codes_test.cpp DEPS rsms_health)
target_compile_definitions(rsms_health_tests PRIVATE RSMS_HEALTH_DOCS="${PROJECT_SOURCE_DIR}/health/docs/README.md")
# The health assessment driven by hand-advanced time: deterministic, no strand, no bus, no sleep.
rsms_add_test(rsms_health_assessor_tests SOURCES health_assessor_test.cpp DEPS rsms_health)
# The shell on real strands and a real bus (the smoke test of its wiring).
rsms_add_test(rsms_health_component_tests SOURCES health_component_test.cpp health_watchdogs_test.cpp
              systemd_watchdog_test.cpp
              DEPS rsms_health_component)
rsms_add_test(rsms_health_config_tests SOURCES health_config_test.cpp DEPS rsms_health_config)
add_dependencies(rsms_health_config_tests rsms)
target_compile_definitions(rsms_health_config_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>"
  RSMS_HEALTH_DOCS="${PROJECT_SOURCE_DIR}/health/docs/README.md")
# The health component on the virtual rig (real acquisition component, simulated cameras on ptys).
rsms_add_test(rsms_health_rig_tests SOURCES health_rig_test.cpp DEPS rsms_health_acquisition rsms_run)
# A camera stall across processes: `rsms acquisition --publish` and `rsms health` as real processes, this test a
# third participant on the bus.
rsms_add_test(rsms_health_process_tests SOURCES health_processes_test.cpp DEPS rsms_platform_dds rsms_idl)
add_dependencies(rsms_health_process_tests rsms)
target_compile_definitions(rsms_health_process_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
