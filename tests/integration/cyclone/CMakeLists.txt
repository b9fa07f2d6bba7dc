# Interoperability with another DDS implementation: Cyclone DDS 0.10 (Debian cyclonedds-dev) reading our
# topics through types that Cyclone's own idlc generates from our IDL.
find_package(CycloneDDS 0.10 REQUIRED)
idlc_generate(TARGET rsms_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/BladeState.idl)
add_executable(rsms_cyclone_blade_state_reader cyclone_blade_state_reader.c)
target_link_libraries(rsms_cyclone_blade_state_reader PRIVATE rsms_cyclone_types CycloneDDS::ddsc)

rsms_add_test(rsms_interop_tests SOURCES cyclone_interop_test.cpp DEPS rsms_platform_dds)
add_dependencies(rsms_interop_tests rsms_cyclone_blade_state_reader rsms)
target_compile_definitions(rsms_interop_tests PRIVATE
  RSMS_CYCLONE_READER_PATH="$<TARGET_FILE:rsms_cyclone_blade_state_reader>" RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
