# rsms_deployment_tests: the deployment configuration (platform/deployment): tables, checks at load over real
# pseudo-terminals and files, the link budget, the docs tables and example.
rsms_add_test(rsms_deployment_tests SOURCES link_budget_test.cpp deployment_config_test.cpp DEPS rsms_deployment util)
set_source_files_properties(deployment_config_test.cpp PROPERTIES COMPILE_DEFINITIONS
  "RSMS_DEPLOYMENT_DOCS=\"${PROJECT_SOURCE_DIR}/platform/deployment/docs/README.md\"")
