# DDS glue: the participant with the project's XML profiles, typed writers and readers, bus events.
find_package(OpenSSL REQUIRED)  # security.cpp checks certificates and signed documents before Fast DDS does
rsms_add_library(rsms_platform_dds SOURCES participant.cpp bus_event.cpp wire_names.cpp security.cpp
  interface_state.cpp
  DEPS rsms_idl rsms_platform_runtime fastrtps fastcdr OpenSSL::Crypto)
# The QoS profiles and the discovery server's configuration, found beside the executable (share/rsms/dds/).
rsms_data_file(rsms_dds_profiles.xml dds/rsms_dds_profiles.xml)
rsms_data_file(rsms_discovery_server.xml dds/rsms_discovery_server.xml)
# The test PKI maker copies the governance document from its own folder (docs/security.md).
rsms_data_file(security/governance.xml dds/security/governance.xml)
rsms_data_file(security/make_test_pki.sh dds/security/make_test_pki.sh PROGRAM)
