# rsms_platform_config_tests: the configuration mechanism (platform/config).
rsms_add_test(rsms_platform_config_tests SOURCES yaml_file_test.cpp parameter_table_test.cpp parameter_sections_test.cpp DEPS rsms_platform_config rsms_estimation)
# Only this source names folders of the repository (an absolute path would miss ccache for every file of the test).
set_source_files_properties(yaml_file_test.cpp PROPERTIES COMPILE_DEFINITIONS
  "RSMS_SHIPPED_CONFIG_DIR=\"${PROJECT_SOURCE_DIR}/simulation/config\";RSMS_KNOWN_HANGS_DIR=\"${PROJECT_SOURCE_DIR}/fuzz/known-hangs\";RSMS_KNOWN_CRASHES_DIR=\"${PROJECT_SOURCE_DIR}/fuzz/known-crashes\"")
