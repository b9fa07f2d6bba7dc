#include "tools/recording/recording_schema.hpp"

namespace rsms::recording {

std::string_view schema_sql() {
  // Conventions: unsigned 64-bit fields are stored as INTEGER (two's complement above 2^63, which a trigger
  // count never reaches); booleans as 0/1; enumerations as their IDL names; sequences as JSON text so that
  // SQLite's json_each() can query them; REAL columns are NULL where the value is NaN (SQLite stores NaN as NULL;
  // `cdr` keeps the exact bits). Times are nanoseconds of the host steady clock unless named wall.
  static constexpr std::string_view sql = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE session (
  rec_seq            INTEGER PRIMARY KEY,
  recv_time_ns       INTEGER NOT NULL,
  session_name       TEXT NOT NULL,
  start_time_ns      INTEGER NOT NULL,
  start_wall_time_ns INTEGER NOT NULL,
  software_version   TEXT NOT NULL,
  source_revision    TEXT NOT NULL,
  triggers_per_rev   INTEGER NOT NULL,
  nominal_rpm        REAL,
  calibration_yaml   TEXT NOT NULL,
  target_yaml        TEXT NOT NULL,
  config_yaml        TEXT NOT NULL,
  cdr                BLOB NOT NULL
);
CREATE TABLE stereo_centroids (
  rec_seq              INTEGER PRIMARY KEY,
  recv_time_ns         INTEGER NOT NULL,
  blade_id             INTEGER NOT NULL,
  seq_no               INTEGER NOT NULL,
  revolution           INTEGER NOT NULL,
  k                    INTEGER NOT NULL,
  triggers_per_rev     INTEGER NOT NULL,
  azimuth_deg          REAL,
  trigger_time_ns      INTEGER NOT NULL,
  trigger_extrapolated INTEGER NOT NULL,
  complete             INTEGER NOT NULL,
  left_received        INTEGER NOT NULL,
  left_frame_counter   INTEGER NOT NULL,
  left_frame_flags     INTEGER NOT NULL,
  left_blob_count      INTEGER NOT NULL,
  left_blobs           TEXT NOT NULL,
  right_received       INTEGER NOT NULL,
  right_frame_counter  INTEGER NOT NULL,
  right_frame_flags    INTEGER NOT NULL,
  right_blob_count     INTEGER NOT NULL,
  right_blobs          TEXT NOT NULL,
  reason               TEXT NOT NULL,
  frame_bytes_time_ns  INTEGER NOT NULL,
  cdr                  BLOB NOT NULL
);
CREATE INDEX stereo_centroids_by_seq ON stereo_centroids (blade_id, seq_no);
CREATE TABLE blade_state (
  rec_seq              INTEGER PRIMARY KEY,
  recv_time_ns         INTEGER NOT NULL,
  blade_id             INTEGER NOT NULL,
  seq_no               INTEGER NOT NULL,
  revolution           INTEGER NOT NULL,
  k                    INTEGER NOT NULL,
  azimuth_deg          REAL,
  trigger_time_ns      INTEGER NOT NULL,
  trigger_extrapolated INTEGER NOT NULL,
  lag_deg              REAL,
  flap_deg             REAL,
  pitch_deg            REAL,
  t_x_mm               REAL,
  t_y_mm               REAL,
  t_z_mm               REAL,
  sigma_lag_deg        REAL,
  sigma_flap_deg       REAL,
  sigma_pitch_deg      REAL,
  status               TEXT NOT NULL,
  reason               TEXT NOT NULL,
  disks_used           INTEGER NOT NULL,
  dropped_disk         TEXT NOT NULL,
  residual_mm          REAL,
  host_latency_ns      INTEGER NOT NULL,
  cdr                  BLOB NOT NULL
);
CREATE INDEX blade_state_by_seq ON blade_state (blade_id, seq_no);
CREATE TABLE rotor_harmonics (
  rec_seq                   INTEGER PRIMARY KEY,
  recv_time_ns              INTEGER NOT NULL,
  blade_id                  INTEGER NOT NULL,
  revolution                INTEGER NOT NULL,
  revolution_start_ns       INTEGER NOT NULL,
  rpm                       REAL,
  samples_expected          INTEGER NOT NULL,
  samples_used              INTEGER NOT NULL,
  determined                INTEGER NOT NULL,
  samples_missing           INTEGER NOT NULL,
  lag_mean_deg              REAL,
  lag_1c_deg                REAL,
  lag_1s_deg                REAL,
  lag_harmonics             TEXT NOT NULL,
  flap_mean_deg             REAL,
  flap_1c_deg               REAL,
  flap_1s_deg               REAL,
  flap_harmonics            TEXT NOT NULL,
  pitch_mean_deg            REAL,
  pitch_1c_deg              REAL,
  pitch_1s_deg              REAL,
  pitch_harmonics           TEXT NOT NULL,
  tpp_longitudinal_tilt_deg REAL,
  tpp_lateral_tilt_deg      REAL,
  cdr                       BLOB NOT NULL
);
CREATE TABLE health_status (
  rec_seq        INTEGER PRIMARY KEY,
  recv_time_ns   INTEGER NOT NULL,
  component_name TEXT NOT NULL,
  unit_name      TEXT NOT NULL,
  seq_no         INTEGER NOT NULL,
  time_ns        INTEGER NOT NULL,
  state          TEXT NOT NULL,
  reason         TEXT NOT NULL,
  triggers       INTEGER NOT NULL,
  valid          INTEGER NOT NULL,
  recovered      INTEGER NOT NULL,
  degraded       INTEGER NOT NULL,
  invalid        INTEGER NOT NULL,
  missing        INTEGER NOT NULL,
  counters       TEXT NOT NULL,
  cdr            BLOB NOT NULL
);
)sql";
  return sql;
}

}  // namespace rsms::recording
