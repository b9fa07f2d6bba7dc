// Reading one topic in rec_seq ranges, as reprocessing does on each estimating thread: the ranges cover
// every row once and in order, each row decodes into the reused sample exactly as a fresh read gives it,
// and a malformed row is named.
#include "tools/recording/row_range_reader.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "tests/support/requirement_tag.hpp"
#include "tests/tools/recording/test_samples.hpp"
#include "tools/recording/recording_writer.hpp"

namespace rec = rsms::recording;
using rsms::test::TempDir;

namespace {

// n StereoCentroids (every ninth incomplete: no right blobs, a reason) between BladeState, harmonics and
// health rows, so that the topic's rec_seq numbers have gaps of different sizes.
void write_recording(const std::string& path, int n) {
  rec::RecordingWriter writer(path, {});
  std::int64_t t = 0;
  writer.append({t, rsms::test::session_sample()}, t);
  for (int i = 0; i < n; ++i) {
    const auto seq = static_cast<std::uint64_t>(i);
    ++t;
    writer.append({t, rsms::test::centroids_sample(seq)}, t);
    ++t;
    writer.append({t, rsms::test::blade_state_sample(seq)}, t);
    if (i % 7 == 6) {
      ++t;
      writer.append({t, rsms::test::harmonics_sample(static_cast<std::uint32_t>(i / 7))}, t);
    }
  }
  writer.close();
}

std::vector<std::vector<std::uint8_t>> read_in_ranges(const std::string& path, std::int64_t rows_per_range,
                                                      std::size_t* ranges_used = nullptr) {
  rec::RecordingReader reader(path);
  const auto ranges = rec::row_ranges(reader.database(), rec::Topic::kStereoCentroids, rows_per_range);
  if (ranges_used != nullptr) *ranges_used = ranges.size();
  rec::RowRangeReader<rsms::StereoCentroids> rows(path);
  std::vector<std::vector<std::uint8_t>> out;
  for (const auto& range : ranges) {
    rows.for_each(range, [&](const rsms::StereoCentroids& c) { out.push_back(rec::to_cdr(c)); });
  }
  return out;
}

}  // namespace

TEST(RowRangeReader, RangesReadEveryRowOnceInOrderAndDecodeAsAFreshRead) {
  RSMS_VERIFIES("LLR-REC-013");
  TempDir dir;
  write_recording(dir.file("r.sqlite"), 200);
  rec::RecordingReader reader(dir.file("r.sqlite"));
  std::vector<std::vector<std::uint8_t>> expected;
  for (const auto& c : reader.all<rsms::StereoCentroids>()) expected.push_back(rec::to_cdr(c));
  ASSERT_EQ(expected.size(), 200u);
  for (const std::int64_t rows_per_range : {1, 7, 64, 1000}) {
    std::size_t ranges = 0;
    // Same bytes: the reused sample (8 blobs, then none, a reason, then none) keeps nothing of the row before.
    EXPECT_EQ(read_in_ranges(dir.file("r.sqlite"), rows_per_range, &ranges), expected) << rows_per_range;
    const auto wanted = (200 + rows_per_range - 1) / rows_per_range;
    EXPECT_GE(static_cast<std::int64_t>(ranges), wanted / 2) << rows_per_range;
    EXPECT_LE(static_cast<std::int64_t>(ranges), wanted * 2) << rows_per_range;
  }
  // Consecutive and closed: each range starts where the one before ends, from the first row to past the last.
  const auto ranges = rec::row_ranges(reader.database(), rec::Topic::kStereoCentroids, 16);
  ASSERT_FALSE(ranges.empty());
  for (std::size_t i = 1; i < ranges.size(); ++i) EXPECT_EQ(ranges[i].first, ranges[i - 1].last);
  EXPECT_TRUE(rec::row_ranges(reader.database(), rec::Topic::kHealthStatus, 16).empty());  // no rows
}

TEST(RowRangeReader, AMalformedRowIsNamedWithItsFileTableAndRecSeq) {
  RSMS_VERIFIES("LLR-REC-013");
  TempDir dir;
  write_recording(dir.file("bad.sqlite"), 10);
  std::int64_t broken = 0;
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(dir.file("bad.sqlite").c_str(), &db), SQLITE_OK);
    sqlite3_stmt* q = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT rec_seq FROM stereo_centroids WHERE seq_no = 4", -1, &q, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
    broken = sqlite3_column_int64(q, 0);
    sqlite3_finalize(q);
    ASSERT_EQ(
        sqlite3_exec(db, "UPDATE stereo_centroids SET cdr = x'00010000ff' WHERE seq_no = 4", nullptr, nullptr, nullptr),
        SQLITE_OK);
    sqlite3_close(db);
  }
  try {
    read_in_ranges(dir.file("bad.sqlite"), 4);
    FAIL() << "a malformed row was read";
  } catch (const rec::RecordingError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(dir.file("bad.sqlite") + ": stereo_centroids row " + std::to_string(broken) +
                           ": malformed CDR bytes"),
              std::string::npos)
        << message;
  }
}
