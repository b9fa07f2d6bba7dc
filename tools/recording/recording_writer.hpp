#pragma once
// Writes samples into a new recording file: SQLite in WAL mode, one prepared INSERT per topic, rows batched
// into transactions that are committed at least every `commit_interval`. With synchronous=NORMAL a committed
// transaction survives the death of the process (SIGKILL), so a killed recorder loses at most the rows of the
// open transaction plus what had not reached it yet. Single-threaded: the Recorder (recorder.hpp) owns it on
// its writer thread. Time is an argument (ARCHITECTURE §1), so batching is tested without a clock.
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tools/recording/recorded_sample.hpp"
#include "tools/recording/sqlite_db.hpp"

namespace rsms::recording {

struct WriterOptions {
  bool overwrite = false;  // false: an existing file is refused (RecordingError naming it)
  std::chrono::nanoseconds commit_interval = std::chrono::milliseconds(250);
  // Extra meta rows stored at creation (domain, partition, created_by, ...).
  std::vector<std::pair<std::string, std::string>> meta;
};

class RecordingWriter {
 public:
  // Creates the file and its schema (meta schema_version, recorder_state "recording"). Throws RecordingError.
  RecordingWriter(const std::string& path, const WriterOptions& options);
  ~RecordingWriter();  // commits what is open; does not mark the file closed (see close())
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Adds one row to the open transaction (opening one if needed) at `now_ns`, then commits if the
  // transaction has been open for commit_interval or longer.
  void append(const Arrival& arrival, std::int64_t now_ns);
  // Commits if the open transaction is at least commit_interval old at `now_ns` (call when idle).
  void poll(std::int64_t now_ns);
  // Commits the open transaction, if any.
  void commit();
  // Commits and marks the recording complete (meta recorder_state "closed"); nothing may be appended after.
  void close();

  void set_meta(const std::string& key, const std::string& value);

  // Rows written per topic (index: Topic), counting rows of uncommitted transactions too.
  const std::array<std::uint64_t, kTopicCount>& rows() const { return rows_; }
  std::uint64_t commits() const { return commits_; }
  const std::string& path() const { return db_->path(); }

 private:
  void insert(const rsms::StereoCentroids& s, std::int64_t rec_seq, std::int64_t recv_ns);
  void insert(const rsms::BladeState& s, std::int64_t rec_seq, std::int64_t recv_ns);
  void insert(const rsms::RotorHarmonics& s, std::int64_t rec_seq, std::int64_t recv_ns);
  void insert(const rsms::HealthStatus& s, std::int64_t rec_seq, std::int64_t recv_ns);
  void insert(const rsms::SessionConfiguration& s, std::int64_t rec_seq, std::int64_t recv_ns);

  std::unique_ptr<Database> db_;
  std::chrono::nanoseconds commit_interval_;
  std::array<std::unique_ptr<Statement>, kTopicCount> insert_;
  std::unique_ptr<Statement> begin_;
  std::unique_ptr<Statement> commit_;
  std::unique_ptr<Statement> meta_;
  bool in_transaction_ = false;
  bool closed_ = false;
  std::int64_t transaction_start_ns_ = 0;
  std::int64_t next_rec_seq_ = 1;
  std::array<std::uint64_t, kTopicCount> rows_{};
  std::uint64_t commits_ = 0;
};

}  // namespace rsms::recording
