#pragma once
// `rsms export`: one CSV file per topic for analysts (RFC 4180, header line, one row per sample in order of
// arrival). The columns are the table's typed columns (tools/docs/recording.md) without the CDR bytes;
// REAL values are written with 17 significant digits so that they read back to the same double.
#include <array>
#include <cstdint>
#include <string>

#include "tools/recording/recorded_sample.hpp"

namespace rsms::recording {

struct ExportResult {
  std::array<std::string, kTopicCount> files;  // path of each CSV written
  std::array<std::uint64_t, kTopicCount> rows{};
};

// Writes DIR/StereoCentroids.csv, DIR/BladeState.csv, ... (DIR is created if needed). Throws RecordingError
// naming the recording or the CSV file that failed.
ExportResult export_csv(const std::string& recording_path, const std::string& directory);

// One CSV field, quoted when it holds a comma, quote or line break.
std::string csv_field(const std::string& value);

}  // namespace rsms::recording
