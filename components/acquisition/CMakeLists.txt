# rsms_acquisition: the acquisition core (camera and trigger-unit link codecs, trigger logic, the trigger
# generator's firmware model, stereo assembly). Pure C++: no I/O, no clock reads; the links live in platform/links.
rsms_add_library(rsms_acquisition SOURCES crc16.cpp frame_codec.cpp trigger_generator.cpp trigger_report_codec.cpp
  stereo_assembler.cpp reported_trigger.cpp DEPS)

# rsms_acquisition_component: the Asio shell (links, decoders, trigger timer, assembler, StereoCentroids out).
rsms_add_library(rsms_acquisition_component SOURCES acquisition_component.cpp
  DEPS rsms_acquisition rsms_platform_links rsms_idl)

# rsms_trigger_input: the trigger-unit link as a TriggerInput (serial or UDP through platform/links; issue 17 item 2).
rsms_add_library(rsms_trigger_input SOURCES link_trigger_input.cpp DEPS rsms_acquisition rsms_platform_links)
