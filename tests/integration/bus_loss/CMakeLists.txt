# Samples lost on the bus, end to end (issue 7 item 4): the real acquisition and estimation processes on one
# computer of the lab network (tools/netlab), the health component in the test process on another, an nftables
# rule dropping a random share of the packets between them. Needs root (CI is); skipped otherwise
# (LLR-HLT-011, LLR-DDS-003).
rsms_add_test(rsms_bus_loss_tests SOURCES sample_lost_test.cpp DEPS rsms_health_component rsms_netlab)
add_dependencies(rsms_bus_loss_tests rsms)
target_compile_definitions(rsms_bus_loss_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
