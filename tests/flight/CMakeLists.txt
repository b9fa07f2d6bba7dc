# rsms_deployment_tests: the deployment configuration (flight): tables, checks at load over real
# pseudo-terminals and files, the link budget, the docs tables and example.
rsms_add_test(rsms_deployment_tests SOURCES link_budget_test.cpp deployment_config_test.cpp deployment_links_test.cpp DEPS rsms_deployment util)
set_source_files_properties(deployment_config_test.cpp PROPERTIES COMPILE_DEFINITIONS
  "RSMS_DEPLOYMENT_DOCS=\"${PROJECT_SOURCE_DIR}/flight/docs/README.md\"")
# rsms-flight run for real: no ground symbol or library in it (nm, readelf), --check-config's verdict.
rsms_add_test(rsms_flight_executable_tests SOURCES flight_executable_test.cpp DEPS util)
add_dependencies(rsms_flight_executable_tests rsms-flight)
target_compile_definitions(rsms_flight_executable_tests PRIVATE RSMS_FLIGHT_PATH="$<TARGET_FILE:rsms-flight>")
