# rsms_recording: the recorder, replay and export of RSMS sessions (ground tool). SQLite files in WAL mode;
# the schema is documented in tools/docs/recording.md. One source per line so that additions do not collide.
find_package(SQLite3 REQUIRED)
rsms_add_library(rsms_recording
  SOURCES
    csv_export.cpp
    recorded_sample.cpp
    recorder.cpp
    recording_reader.cpp
    recording_schema.cpp
    recording_subscriber.cpp
    recording_writer.cpp
    replay_publisher.cpp
    recorded_blob_source.cpp
    reprocess.cpp
    row_range_reader.cpp
    sqlite_db.cpp
    text_format.cpp
  DEPS
    rsms_estimation
    rsms_acquisition
    rsms_simulation
    rsms_platform_dds
    rsms_idl
    SQLite::SQLite3
    Threads::Threads
)
