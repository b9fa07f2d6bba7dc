# Across hosts (issue 6 item 7): acquisition, estimation and the PAI each in a network namespace of its own,
# joined by veth links to a bridge; with multicast discovery and with a discovery server. Needs root (CI is);
# skipped otherwise (LLR-PRC-004, LLR-DDS-007).
rsms_add_test(rsms_multihost_tests SOURCES multihost_test.cpp DEPS rsms_netlab)
add_dependencies(rsms_multihost_tests rsms)
target_compile_definitions(rsms_multihost_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>"
  RSMS_DISCOVERY_SERVER_XML="${PROJECT_SOURCE_DIR}/platform/dds/rsms_discovery_server.xml")
