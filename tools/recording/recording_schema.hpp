#pragma once
// The SQLite schema of an RSMS recording (documented column by column in tools/docs/recording.md).
// One table per topic: typed columns for analysts plus `cdr`, the sample's CDR bytes, from which the sample is
// rebuilt exactly. Every table's `rec_seq` (its rowid) is the order of arrival over all topics, so a replay
// merges the tables on it.
#include <string_view>

namespace rsms::recording {

// Bumped on every change of a table or column; readers refuse other versions.
inline constexpr int kSchemaVersion = 2;  // 2: frame flags per camera (StereoCentroids.idl frame_flags)

// The DDL of a new recording, run once in one transaction.
std::string_view schema_sql();

}  // namespace rsms::recording
