# rsms_acquisition: the acquisition core (camera link codec, trigger logic, stereo assembly). Pure C++: no I/O,
# no clock reads; the links live in platform/links, the Asio/DDS shell in a later issue.
rsms_add_library(rsms_acquisition SOURCES crc16.cpp frame_codec.cpp trigger_generator.cpp stereo_assembler.cpp DEPS)

# rsms_acquisition_component: the Asio shell (links, decoders, trigger timer, assembler, StereoCentroids out).
rsms_add_library(rsms_acquisition_component SOURCES acquisition_component.cpp
  DEPS rsms_acquisition rsms_platform_links rsms_idl)
