# The recorder, replay and export: real SQLite files in a temporary directory, real Fast DDS participants
# (a domain and partition per test process) and the real rsms executable.
rsms_add_test(rsms_recording_tests
  SOURCES recording_file_test.cpp recording_process_test.cpp background_process.cpp recorded_blob_source_test.cpp
    ordered_batch_pipeline_test.cpp row_range_reader_test.cpp
  DEPS rsms_recording rsms_run rsms_simulation rsms_estimation rsms_estimation_stage rsms_platform_dds)
add_dependencies(rsms_recording_tests rsms)
target_compile_definitions(rsms_recording_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
