# DDS Security (issue 10): the checks on security files (unit) and real secured rsms processes, on a test PKI made
# by platform/dds/security/make_test_pki.sh when each test runs (LLR-SEC-001..006).
set(rsms_pki_script ${PROJECT_SOURCE_DIR}/platform/dds/security/make_test_pki.sh)
rsms_add_test(rsms_security_files_tests SOURCES security_files_test.cpp
  DEPS rsms_platform_dds)
target_compile_definitions(rsms_security_files_tests PRIVATE RSMS_PKI_SCRIPT="${rsms_pki_script}")
rsms_add_test(rsms_security_process_tests SOURCES security_process_test.cpp
  DEPS rsms_platform_dds)
add_dependencies(rsms_security_process_tests rsms)
target_compile_definitions(rsms_security_process_tests PRIVATE RSMS_PKI_SCRIPT="${rsms_pki_script}"
  RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
