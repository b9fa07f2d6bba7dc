# DDS glue: the participant with the project's XML profiles, typed writers and readers, bus events.
find_package(OpenSSL REQUIRED)  # security.cpp checks certificates and signed documents before Fast DDS does
rsms_add_library(rsms_platform_dds SOURCES participant.cpp bus_event.cpp wire_names.cpp security.cpp
  interface_state.cpp
  DEPS rsms_idl fastrtps fastcdr OpenSSL::Crypto)
target_compile_definitions(rsms_platform_dds PRIVATE
  RSMS_DDS_PROFILES_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/rsms_dds_profiles.xml")
