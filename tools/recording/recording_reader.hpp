#pragma once
// Reads a recording back: the meta rows, the row counts and the samples, rebuilt exactly from their CDR
// bytes, per topic or merged over all topics in the order the recorder received them. Opens the file
// read-only; a file killed mid-recording (its -wal file still there) reads as far as its last commit.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tools/recording/recorded_sample.hpp"
#include "tools/recording/sqlite_db.hpp"

namespace rsms::recording {

class RecordingReader {
 public:
  // Throws RecordingError naming the file when it does not exist, is not a recording or has another
  // schema version.
  explicit RecordingReader(const std::string& path);

  const std::string& path() const { return db_->path(); }
  std::map<std::string, std::string> meta();
  std::array<std::uint64_t, kTopicCount> row_counts();

  // Every sample of `topic` in order of arrival; the callback returns false to stop early.
  void for_each(Topic topic, const std::function<bool(Arrival&&)>& visit);
  // Every sample of every topic, merged in order of arrival (rec_seq).
  void for_each_arrival(const std::function<bool(Arrival&&)>& visit);

  template <typename Sample>
  std::vector<Sample> all();

  Database& database() { return *db_; }

 private:
  std::unique_ptr<Database> db_;
};

template <typename Sample>
std::vector<Sample> RecordingReader::all() {
  constexpr Topic topic = topic_of_type<Sample>();
  std::vector<Sample> out;
  for_each(topic, [&](Arrival&& a) {
    out.push_back(std::get<Sample>(std::move(a.sample)));
    return true;
  });
  return out;
}

}  // namespace rsms::recording
