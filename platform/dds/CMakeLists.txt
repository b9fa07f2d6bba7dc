# DDS glue: the participant with the project's XML profiles, typed writers and readers, bus events.
rsms_add_library(rsms_platform_dds SOURCES participant.cpp bus_event.cpp wire_names.cpp DEPS rsms_idl fastrtps fastcdr)
target_compile_definitions(rsms_platform_dds PRIVATE
  RSMS_DDS_PROFILES_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/rsms_dds_profiles.xml")
