rsms_add_test(rsms_idl_tests SOURCES idl_roundtrip_test.cpp DEPS rsms_idl)
