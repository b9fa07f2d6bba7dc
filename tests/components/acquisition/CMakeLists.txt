rsms_add_test(rsms_acquisition_tests SOURCES ../../support/allocation_counter.cpp crc16_test.cpp frame_codec_test.cpp trigger_generator_test.cpp stereo_assembler_test.cpp
  trigger_report_codec_test.cpp reported_trigger_test.cpp DEPS rsms_acquisition)
# The chain over real pseudo-terminals: simulated cameras, links, acquisition component (issue 5).
rsms_add_test(rsms_acquisition_chain_tests SOURCES acquisition_chain_test.cpp acquisition_component_test.cpp
  DEPS rsms_acquisition_component rsms_simulated_cameras)
rsms_add_test(rsms_acquisition_process_tests SOURCES acquisition_process_test.cpp DEPS)
add_dependencies(rsms_acquisition_process_tests rsms)
target_compile_definitions(rsms_acquisition_process_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
# The trigger-unit link as a TriggerInput over a real pty and a real UDP socket (issue 17 item 2).
rsms_add_test(rsms_trigger_input_tests SOURCES link_trigger_input_test.cpp DEPS rsms_trigger_input util)
