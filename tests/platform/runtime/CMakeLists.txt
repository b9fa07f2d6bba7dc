# rsms_platform_runtime_tests: the shipped data files' lookup beside the executable (platform/runtime/data_paths).
rsms_add_test(rsms_platform_runtime_tests SOURCES data_paths_test.cpp DEPS rsms_platform_runtime)
