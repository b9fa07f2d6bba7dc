# rsms_deployment_tests: the deployment configuration (flight): tables, checks at load over real
# pseudo-terminals and files, the link budget, the docs tables and example.
rsms_add_test(rsms_deployment_tests SOURCES link_budget_test.cpp deployment_config_test.cpp deployment_links_test.cpp DEPS rsms_deployment util)
set_source_files_properties(deployment_config_test.cpp PROPERTIES COMPILE_DEFINITIONS
  "RSMS_DEPLOYMENT_DOCS=\"${PROJECT_SOURCE_DIR}/flight/docs/README.md\"")
# rsms-flight run for real: no ground symbol or library in it (nm, readelf), --check-config's verdict.
rsms_add_test(rsms_flight_executable_tests SOURCES flight_executable_test.cpp DEPS util)
add_dependencies(rsms_flight_executable_tests rsms-flight)
target_compile_definitions(rsms_flight_executable_tests PRIVATE RSMS_FLIGHT_PATH="$<TARGET_FILE:rsms-flight>")
# rsms-flight runs the roles for real: ptys played by the test as the trigger unit and two cameras, BladeState read
# from it over DDS (issue 17 items 2 and 4). Ground code (the rig's projection) in the test only.
rsms_add_test(rsms_flight_run_tests SOURCES flight_run_test.cpp DEPS rsms_simulated_cameras rsms_simulation rsms_acquisition rsms_estimation rsms_platform_dds rsms_idl util)
add_dependencies(rsms_flight_run_tests rsms-flight)
target_compile_definitions(rsms_flight_run_tests PRIVATE RSMS_FLIGHT_PATH="$<TARGET_FILE:rsms-flight>")
