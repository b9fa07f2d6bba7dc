#include "tools/recording/recording_reader.hpp"

#include <limits>

#include "tools/recording/recording_schema.hpp"

namespace rsms::recording {

RecordingReader::RecordingReader(const std::string& path)
    : db_(std::make_unique<Database>(path, Database::Mode::kReadOnly)) {
  std::string version;
  try {
    version = db_->query_text("SELECT value FROM meta WHERE key = 'schema_version'");
  } catch (const RecordingError&) {
    throw RecordingError(path + ": not an RSMS recording (no meta table)");
  }
  if (version != std::to_string(kSchemaVersion)) {
    throw RecordingError(path + ": recording schema version '" + version + "', this rsms reads version " +
                         std::to_string(kSchemaVersion));
  }
}

std::map<std::string, std::string> RecordingReader::meta() {
  std::map<std::string, std::string> out;
  Statement q(*db_, "SELECT key, value FROM meta");
  while (q.step()) out[q.column_text(0)] = q.column_text(1);
  return out;
}

std::array<std::uint64_t, kTopicCount> RecordingReader::row_counts() {
  std::array<std::uint64_t, kTopicCount> out{};
  for (const Topic topic : kAllTopics) {
    Statement q(*db_, "SELECT count(*) FROM " + std::string(table_name(topic)));
    if (q.step()) out[static_cast<std::size_t>(topic)] = static_cast<std::uint64_t>(q.column_int(0));
  }
  return out;
}

namespace {

std::string select_sql(Topic topic) {
  return "SELECT rec_seq, recv_time_ns, cdr FROM " + std::string(table_name(topic)) + " ORDER BY rec_seq";
}

Arrival decode(Statement& q, Topic topic, const std::string& path) {
  try {
    return Arrival{q.column_int(1), from_cdr(topic, q.column_blob(2))};
  } catch (const std::runtime_error& e) {
    throw RecordingError(path + ": " + std::string(table_name(topic)) + " row " + std::to_string(q.column_int(0)) +
                         ": " + e.what());
  }
}

}  // namespace

void RecordingReader::for_each(Topic topic, const std::function<bool(Arrival&&)>& visit) {
  Statement q(*db_, select_sql(topic));
  while (q.step()) {
    if (!visit(decode(q, topic, path()))) return;
  }
}

void RecordingReader::for_each_arrival(const std::function<bool(Arrival&&)>& visit) {
  // A k-way merge of the tables on rec_seq (each table is already in rec_seq order: its rowid).
  std::array<std::unique_ptr<Statement>, kTopicCount> cursors;
  std::array<std::int64_t, kTopicCount> head{};
  constexpr std::int64_t kDone = std::numeric_limits<std::int64_t>::max();
  for (const Topic topic : kAllTopics) {
    const auto i = static_cast<std::size_t>(topic);
    cursors[i] = std::make_unique<Statement>(*db_, select_sql(topic));
    head[i] = cursors[i]->step() ? cursors[i]->column_int(0) : kDone;
  }
  for (;;) {
    std::size_t next = 0;
    for (std::size_t i = 1; i < kTopicCount; ++i) {
      if (head[i] < head[next]) next = i;
    }
    if (head[next] == kDone) return;
    if (!visit(decode(*cursors[next], static_cast<Topic>(next), path()))) return;
    head[next] = cursors[next]->step() ? cursors[next]->column_int(0) : kDone;
  }
}

}  // namespace rsms::recording
