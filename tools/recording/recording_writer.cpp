#include "tools/recording/recording_writer.hpp"

#include <filesystem>

#include "platform/dds/wire_names.hpp"
#include "tools/recording/recording_schema.hpp"
#include "tools/recording/text_format.hpp"

namespace rsms::recording {

namespace {

std::string insert_sql(std::string_view table, int columns) {
  std::string sql = "INSERT INTO " + std::string(table) + " VALUES (";
  for (int i = 0; i < columns; ++i) sql += i == 0 ? "?" : ",?";
  return sql + ")";
}

// Number of columns of each table, in Topic order (recording_schema.cpp).
constexpr std::array<int, kTopicCount> kColumns{24, 25, 25, 16, 13};

std::string blobs_json(const std::vector<rsms::Blob>& blobs) {
  std::string out = "[";
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    if (i != 0) out += ',';
    out += '[' + format_float(blobs[i].x_px()) + ',' + format_float(blobs[i].y_px()) + ',' +
           format_float(blobs[i].area_px()) + ']';
  }
  return out + ']';
}

std::string harmonics_json(const rsms::AngleHarmonics& h) {
  auto list = [](const std::vector<double>& values) {
    std::string out = "[";
    for (std::size_t i = 0; i < values.size(); ++i) out += (i == 0 ? "" : ",") + json_number(values[i]);
    return out + ']';
  };
  return "{\"cos_deg\":" + list(h.cos_deg()) + ",\"sin_deg\":" + list(h.sin_deg()) + '}';
}

std::int64_t as_int(std::uint64_t value) { return static_cast<std::int64_t>(value); }

}  // namespace

RecordingWriter::RecordingWriter(const std::string& path, const WriterOptions& options)
    : commit_interval_(options.commit_interval) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    if (!options.overwrite) throw RecordingError(path + ": file exists (use --force to overwrite it)");
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(path + suffix, ec);
  }
  db_ = std::make_unique<Database>(path, Database::Mode::kCreate);
  // WAL: readers never block the writer and a commit is one append to the log; NORMAL: a commit survives the
  // process being killed (only an OS crash or power loss can lose the last commits).
  if (db_->query_text("PRAGMA journal_mode=WAL") != "wal") {
    throw RecordingError(path + ": the file system does not support SQLite WAL mode");
  }
  db_->exec("PRAGMA synchronous=NORMAL");
  db_->exec("BEGIN");
  db_->exec(schema_sql());
  meta_ = std::make_unique<Statement>(*db_, "INSERT OR REPLACE INTO meta VALUES (?, ?)");
  set_meta("schema_version", std::to_string(kSchemaVersion));
  set_meta("recorder_state", "recording");
  for (const auto& [key, value] : options.meta) set_meta(key, value);
  db_->exec("COMMIT");
  for (const Topic topic : kAllTopics) {
    const auto i = static_cast<std::size_t>(topic);
    insert_[i] = std::make_unique<Statement>(*db_, insert_sql(table_name(topic), kColumns[i]));
  }
  begin_ = std::make_unique<Statement>(*db_, "BEGIN");
  commit_ = std::make_unique<Statement>(*db_, "COMMIT");
}

RecordingWriter::~RecordingWriter() {
  try {
    commit();
  } catch (...) {  // a destructor must not throw; close() reports commit errors to callers who care
  }
}

void RecordingWriter::set_meta(const std::string& key, const std::string& value) {
  meta_->bind(1, key);
  meta_->bind(2, value);
  meta_->run();
}

void RecordingWriter::append(const Arrival& arrival, std::int64_t now_ns) {
  if (closed_) throw RecordingError(path() + ": append after close");
  if (!in_transaction_) {
    begin_->run();
    in_transaction_ = true;
    transaction_start_ns_ = now_ns;
  }
  const std::int64_t rec_seq = next_rec_seq_++;
  std::visit([&](const auto& s) { insert(s, rec_seq, arrival.recv_time_ns); }, arrival.sample);
  ++rows_[arrival.sample.index()];
  poll(now_ns);
}

void RecordingWriter::poll(std::int64_t now_ns) {
  if (in_transaction_ && now_ns - transaction_start_ns_ >= commit_interval_.count()) commit();
}

void RecordingWriter::commit() {
  if (!in_transaction_) return;
  commit_->run();
  in_transaction_ = false;
  ++commits_;
}

void RecordingWriter::close() {
  if (closed_) return;
  commit();
  set_meta("recorder_state", "closed");
  closed_ = true;
}

void RecordingWriter::insert(const rsms::StereoCentroids& s, std::int64_t rec_seq, std::int64_t recv_ns) {
  Statement& q = *insert_[static_cast<std::size_t>(Topic::kStereoCentroids)];
  int i = 0;
  q.bind(++i, rec_seq);
  q.bind(++i, recv_ns);
  q.bind(++i, std::int64_t{s.blade_id()});
  q.bind(++i, as_int(s.seq_no()));
  q.bind(++i, std::int64_t{s.revolution()});
  q.bind(++i, std::int64_t{s.k()});
  q.bind(++i, std::int64_t{s.triggers_per_rev()});
  q.bind(++i, s.azimuth_deg());
  q.bind(++i, std::int64_t{s.trigger_time_ns()});
  q.bind(++i, std::int64_t{s.trigger_extrapolated()});
  q.bind(++i, std::int64_t{s.complete()});
  for (const rsms::CameraCentroids* camera : {&s.left(), &s.right()}) {
    q.bind(++i, std::int64_t{camera->received()});
    q.bind(++i, std::int64_t{camera->frame_counter()});
    q.bind(++i, std::int64_t{camera->frame_flags()});
    q.bind(++i, static_cast<std::int64_t>(camera->blobs().size()));
    q.bind(++i, blobs_json(camera->blobs()));
  }
  q.bind(++i, std::string_view(s.reason().c_str(), s.reason().size()));
  q.bind(++i, std::int64_t{s.frame_bytes_time_ns()});
  q.bind_blob(++i, to_cdr(s));
  q.run();
}

void RecordingWriter::insert(const rsms::BladeState& s, std::int64_t rec_seq, std::int64_t recv_ns) {
  Statement& q = *insert_[static_cast<std::size_t>(Topic::kBladeState)];
  int i = 0;
  q.bind(++i, rec_seq);
  q.bind(++i, recv_ns);
  q.bind(++i, std::int64_t{s.blade_id()});
  q.bind(++i, as_int(s.seq_no()));
  q.bind(++i, std::int64_t{s.revolution()});
  q.bind(++i, std::int64_t{s.k()});
  q.bind(++i, s.azimuth_deg());
  q.bind(++i, std::int64_t{s.trigger_time_ns()});
  q.bind(++i, std::int64_t{s.trigger_extrapolated()});
  q.bind(++i, s.lag_deg());
  q.bind(++i, s.flap_deg());
  q.bind(++i, s.pitch_deg());
  for (const double t : s.t_mm()) q.bind(++i, t);
  q.bind(++i, s.sigma_lag_deg());
  q.bind(++i, s.sigma_flap_deg());
  q.bind(++i, s.sigma_pitch_deg());
  q.bind(++i, std::string_view(dds::to_string(s.status())));
  q.bind(++i, std::string_view(s.reason().c_str(), s.reason().size()));
  q.bind(++i, std::int64_t{s.disks_used()});
  const char dropped = s.dropped_disk();
  q.bind(++i, dropped == '\0' ? std::string_view() : std::string_view(&dropped, 1));
  q.bind(++i, s.residual_mm());
  q.bind(++i, std::int64_t{s.host_latency_ns()});
  q.bind_blob(++i, to_cdr(s));
  q.run();
}

void RecordingWriter::insert(const rsms::RotorHarmonics& s, std::int64_t rec_seq, std::int64_t recv_ns) {
  Statement& q = *insert_[static_cast<std::size_t>(Topic::kRotorHarmonics)];
  int i = 0;
  q.bind(++i, rec_seq);
  q.bind(++i, recv_ns);
  q.bind(++i, std::int64_t{s.blade_id()});
  q.bind(++i, std::int64_t{s.revolution()});
  q.bind(++i, std::int64_t{s.revolution_start_ns()});
  q.bind(++i, s.rpm());
  q.bind(++i, std::int64_t{s.samples_expected()});
  q.bind(++i, std::int64_t{s.samples_used()});
  q.bind(++i, std::int64_t{s.determined()});
  q.bind(++i, std::int64_t{s.samples_missing()});
  for (const rsms::AngleHarmonics* h : {&s.lag(), &s.flap(), &s.pitch()}) {
    q.bind(++i, h->mean_deg());
    if (h->cos_deg().empty()) {
      q.bind_null(++i);
    } else {
      q.bind(++i, h->cos_deg()[0]);
    }
    if (h->sin_deg().empty()) {
      q.bind_null(++i);
    } else {
      q.bind(++i, h->sin_deg()[0]);
    }
    q.bind(++i, harmonics_json(*h));
  }
  q.bind(++i, s.tpp_longitudinal_tilt_deg());
  q.bind(++i, s.tpp_lateral_tilt_deg());
  q.bind_blob(++i, to_cdr(s));
  q.run();
}

void RecordingWriter::insert(const rsms::HealthStatus& s, std::int64_t rec_seq, std::int64_t recv_ns) {
  Statement& q = *insert_[static_cast<std::size_t>(Topic::kHealthStatus)];
  int i = 0;
  q.bind(++i, rec_seq);
  q.bind(++i, recv_ns);
  q.bind(++i, std::string_view(s.component_name().c_str(), s.component_name().size()));
  q.bind(++i, std::string_view(s.unit_name().c_str(), s.unit_name().size()));
  q.bind(++i, as_int(s.seq_no()));
  q.bind(++i, std::int64_t{s.time_ns()});
  q.bind(++i, std::string_view(dds::to_string(s.state())));
  q.bind(++i, std::string_view(s.reason().c_str(), s.reason().size()));
  for (const std::uint64_t count : {s.triggers(), s.valid(), s.recovered(), s.degraded(), s.invalid(), s.missing()}) {
    q.bind(++i, as_int(count));
  }
  std::string counters = "{";
  for (std::size_t c = 0; c < s.counters().size(); ++c) {
    const auto& counter = s.counters()[c];
    counters += (c == 0 ? "" : ",") + json_string(counter.name().to_string()) + ':' + std::to_string(counter.value());
  }
  q.bind(++i, counters + '}');
  q.bind_blob(++i, to_cdr(s));
  q.run();
}

void RecordingWriter::insert(const rsms::SessionConfiguration& s, std::int64_t rec_seq, std::int64_t recv_ns) {
  Statement& q = *insert_[static_cast<std::size_t>(Topic::kSessionConfiguration)];
  int i = 0;
  q.bind(++i, rec_seq);
  q.bind(++i, recv_ns);
  q.bind(++i, std::string_view(s.session_name().c_str(), s.session_name().size()));
  q.bind(++i, std::int64_t{s.start_time_ns()});
  q.bind(++i, std::int64_t{s.start_wall_time_ns()});
  q.bind(++i, std::string_view(s.software_version().c_str(), s.software_version().size()));
  q.bind(++i, std::string_view(s.source_revision().c_str(), s.source_revision().size()));
  q.bind(++i, std::int64_t{s.triggers_per_rev()});
  q.bind(++i, s.nominal_rpm());
  q.bind(++i, std::string_view(s.calibration_yaml()));
  q.bind(++i, std::string_view(s.target_yaml()));
  q.bind(++i, std::string_view(s.config_yaml()));
  q.bind_blob(++i, to_cdr(s));
  q.run();
}

}  // namespace rsms::recording
