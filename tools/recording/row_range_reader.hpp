#pragma once
// The rows of one topic in a range of rec_seq, read on a connection of its own and decoded into one reused
// sample. Reprocessing reads a recording in such ranges on every estimating thread at once: one reading
// thread cannot keep several estimating threads busy (decoding is a fair share of the work), and an SQLite
// connection serves one thread at a time, so each thread has a reader of its own.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tools/recording/recorded_sample.hpp"
#include "tools/recording/recording_reader.hpp"
#include "tools/recording/sqlite_db.hpp"

namespace rsms::recording {

// A reader for a pass over many rows, each page read once: its connection keeps a page cache of 64 pages
// rather than SQLite's 2 MB. Each page read then lands in a buffer already in use instead of fresh memory,
// whose first touch (a page fault) costs about as much as the read itself on the build machine's VM.
// rsms_replay_bench, reprocessing's CPU over all threads: 121 ms with 64 pages, 135 ms with 2 MB, 137-142 ms
// with the file memory-mapped (each page a first touch).
RecordingReader open_for_one_pass(const std::string& path);

// first <= rec_seq < last.
struct RowRange {
  std::int64_t first = 0;
  std::int64_t last = 0;
};

// Consecutive ranges that cover every row of `topic` in `db`, of about `rows_per_range` rows each where
// the topic's rows are spread evenly over rec_seq (the other topics' rows take rec_seq numbers in between).
// Empty when the topic has no rows.
std::vector<RowRange> row_ranges(Database& db, Topic topic, std::int64_t rows_per_range);

template <typename Sample>
class RowRangeReader {
 public:
  static constexpr Topic kTopic = topic_of_type<Sample>();

  // Opens `path` read-only (RecordingReader's checks).
  explicit RowRangeReader(const std::string& path)
      : reader_(open_for_one_pass(path)),
        select_(reader_.database(), "SELECT rec_seq, cdr FROM " + std::string(table_name(kTopic)) +
                                        " WHERE rec_seq >= ?1 AND rec_seq < ?2 ORDER BY rec_seq") {}

  // visit(const Sample&) for every row of the range in rec_seq order; the sample is the same object each
  // time, overwritten by the next row. Throws RecordingError naming the file and the row of a malformed one.
  template <typename Visit>
  void for_each(RowRange range, Visit&& visit) {
    struct Reset {  // ready for the next range on every way out, an exception included
      Statement& statement;
      ~Reset() { statement.reset(); }
    } reset{select_};
    select_.bind(1, range.first);
    select_.bind(2, range.last);
    while (select_.step()) {
      try {
        from_cdr(select_.column_blob(1), sample_);
      } catch (const std::runtime_error& e) {
        throw RecordingError(reader_.path() + ": " + std::string(table_name(kTopic)) + " row " +
                             std::to_string(select_.column_int(0)) + ": " + e.what());
      }
      visit(std::as_const(sample_));
    }
  }

  const std::string& path() const { return reader_.path(); }

 private:
  RecordingReader reader_;
  Statement select_;
  Sample sample_;
};

}  // namespace rsms::recording
