rsms_add_test(rsms_dds_tests SOURCES dds_bus_test.cpp participant_profile_test.cpp DEPS rsms_platform_dds)
# Its own binary: the test moves its process onto a computer of the netns lab while single-threaded (root).
rsms_add_test(rsms_dds_interface_wait_tests SOURCES interface_wait_test.cpp DEPS rsms_platform_dds rsms_netlab)
