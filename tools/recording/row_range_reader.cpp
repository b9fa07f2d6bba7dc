#include "tools/recording/row_range_reader.hpp"

#include <algorithm>

namespace rsms::recording {

RecordingReader open_for_one_pass(const std::string& path) {
  RecordingReader reader(path);
  // Enough for the B-tree path of a scan (three or four levels here) and the statement's other pages.
  reader.database().exec("PRAGMA cache_size = 64");
  return reader;
}

std::vector<RowRange> row_ranges(Database& db, Topic topic, std::int64_t rows_per_range) {
  Statement q(db, "SELECT min(rec_seq), max(rec_seq), count(*) FROM " + std::string(table_name(topic)));
  if (!q.step()) return {};
  const std::int64_t rows = q.column_int(2);
  if (rows == 0) return {};
  const std::int64_t first = q.column_int(0);
  const std::int64_t end = q.column_int(1) + 1;
  // rec_seq numbers per row of the topic, times the rows wanted (in double: the product may not fit in 64
  // bits; the width only has to be about right).
  const double numbers_per_row = static_cast<double>(end - first) / static_cast<double>(rows);
  const auto width = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(numbers_per_row * static_cast<double>(std::max<std::int64_t>(1, rows_per_range))));
  std::vector<RowRange> out;
  for (std::int64_t from = first; from < end; from = out.back().last) {
    out.push_back({from, end - from > width ? from + width : end});
  }
  return out;
}

}  // namespace rsms::recording
