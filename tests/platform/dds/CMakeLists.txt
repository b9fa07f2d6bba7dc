rsms_add_test(rsms_dds_tests SOURCES dds_bus_test.cpp DEPS rsms_platform_dds)
