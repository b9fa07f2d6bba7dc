// The recording file on its own (no DDS, no processes): schema round trip, typed columns, meta, WAL and
// batching, the bounded queue, CSV export. Real SQLite files in a temporary directory.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tests/support/requirement_tag.hpp"
#include "tests/tools/recording/test_samples.hpp"
#include "tools/recording/csv_export.hpp"
#include "tools/recording/recorder.hpp"
#include "tools/recording/recording_reader.hpp"
#include "tools/recording/recording_schema.hpp"
#include "tools/recording/recording_writer.hpp"

namespace rec = rsms::recording;
using rsms::test::TempDir;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// Writes n samples of every periodic topic, one session and a few health/harmonics rows; returns the arrivals.
std::vector<rec::Arrival> write_recording(const std::string& path, int n, bool close = true) {
  std::vector<rec::Arrival> arrivals;
  std::int64_t t = 10 * kMs;
  arrivals.push_back({t, rsms::test::session_sample()});
  for (int i = 0; i < n; ++i) {
    const auto seq = static_cast<std::uint64_t>(i);
    arrivals.push_back({t += 2 * kMs, rsms::test::centroids_sample(seq)});
    arrivals.push_back({t += 1 * kMs, rsms::test::blade_state_sample(seq)});
    if (i % 7 == 6) arrivals.push_back({t += 1 * kMs, rsms::test::harmonics_sample(static_cast<std::uint32_t>(i / 7))});
    if (i % 10 == 0) arrivals.push_back({t += 1 * kMs, rsms::test::health_sample(seq / 10)});
  }
  rec::RecordingWriter writer(path, {});
  for (const auto& a : arrivals) writer.append(a, a.recv_time_ns);
  if (close) writer.close();
  return arrivals;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find("\r\n", start)) != std::string::npos; start = end + 2) {
    out.push_back(text.substr(start, end - start));
  }
  return out;
}

}  // namespace

TEST(RecordingFile, EverySampleReadsBackIdenticalInOrderOfArrival) {
  RSMS_VERIFIES("LLR-REC-001");
  TempDir dir;
  const auto written = write_recording(dir.file("r.sqlite"), 30);
  rec::RecordingReader reader(dir.file("r.sqlite"));
  std::vector<rec::Arrival> read;
  reader.for_each_arrival([&](rec::Arrival&& a) {
    read.push_back(std::move(a));
    return true;
  });
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].recv_time_ns, written[i].recv_time_ns) << i;
    EXPECT_TRUE(read[i].sample == written[i].sample)
        << "arrival " << i << " (" << rec::topic_name(rec::topic_of(written[i].sample)) << ")";
  }
  const auto counts = reader.row_counts();
  EXPECT_EQ(counts[static_cast<std::size_t>(rec::Topic::kBladeState)], 30u);
  EXPECT_EQ(counts[static_cast<std::size_t>(rec::Topic::kStereoCentroids)], 30u);
  EXPECT_EQ(counts[static_cast<std::size_t>(rec::Topic::kRotorHarmonics)], 4u);
  EXPECT_EQ(counts[static_cast<std::size_t>(rec::Topic::kHealthStatus)], 3u);
  EXPECT_EQ(counts[static_cast<std::size_t>(rec::Topic::kSessionConfiguration)], 1u);
  const auto states = reader.all<rsms::BladeState>();
  ASSERT_EQ(states.size(), 30u);
  EXPECT_TRUE(states[17] == rsms::test::blade_state_sample(17));
}

TEST(RecordingFile, NanAnglesKeepTheirBitsAndReadAsNullColumns) {
  RSMS_VERIFIES("LLR-REC-001");
  TempDir dir;
  auto invalid = rsms::test::blade_state_sample(3);
  invalid.status(rsms::sample_status::INVALID);
  invalid.flap_deg(std::nan(""));
  {
    rec::RecordingWriter writer(dir.file("nan.sqlite"), {});
    writer.append({1, invalid}, 1);
    writer.close();
  }
  rec::RecordingReader reader(dir.file("nan.sqlite"));
  const auto states = reader.all<rsms::BladeState>();
  ASSERT_EQ(states.size(), 1u);
  EXPECT_TRUE(std::isnan(states[0].flap_deg()));
  EXPECT_EQ(states[0].lag_deg(), invalid.lag_deg());
  rec::Statement q(reader.database(), "SELECT flap_deg IS NULL, status FROM blade_state");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_int(0), 1);
  EXPECT_EQ(q.column_text(1), "INVALID");
}

TEST(RecordingFile, TypedColumnsHoldTheFieldsForAnalysts) {
  RSMS_VERIFIES("LLR-REC-001", "LLR-REC-002");
  TempDir dir;
  write_recording(dir.file("r.sqlite"), 12);
  rec::RecordingReader reader(dir.file("r.sqlite"));
  auto& db = reader.database();
  const auto expected = rsms::test::blade_state_sample(8);
  rec::Statement q(db,
                   "SELECT flap_deg, lag_deg, status, dropped_disk, disks_used, reason, t_y_mm FROM blade_state "
                   "WHERE blade_id = 1 AND seq_no = 8");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_double(0), expected.flap_deg());
  EXPECT_EQ(q.column_double(1), expected.lag_deg());
  EXPECT_EQ(q.column_text(2), "RECOVERED");
  EXPECT_EQ(q.column_text(3), "C");
  EXPECT_EQ(q.column_int(4), 7);
  EXPECT_EQ(q.column_text(5), expected.reason().to_string());
  EXPECT_EQ(q.column_double(6), -0.2);
  // Sequences are JSON text that SQLite itself can take apart.
  EXPECT_EQ(db.query_text("SELECT json_array_length(left_blobs) FROM stereo_centroids WHERE seq_no = 2"), "8");
  EXPECT_EQ(db.query_text("SELECT left_frame_flags FROM stereo_centroids WHERE seq_no = 3"), "3");
  EXPECT_EQ(db.query_text("SELECT json_extract(left_blobs, '$[1][0]') FROM stereo_centroids WHERE seq_no = 0"),
            "110.25");
  EXPECT_EQ(db.query_text("SELECT json_extract(counters, '$.crc_errors') FROM health_status LIMIT 1"), "17");
  EXPECT_EQ(db.query_text("SELECT flap_1s_deg FROM rotor_harmonics LIMIT 1"), "0.5");
  EXPECT_EQ(db.query_text("SELECT json_extract(flap_harmonics, '$.cos_deg[1]') FROM rotor_harmonics LIMIT 1"),
            "-0.125");
  EXPECT_EQ(db.query_text("SELECT calibration_yaml FROM session"), rsms::test::session_sample().calibration_yaml());
  EXPECT_EQ(db.query_text("SELECT software_version FROM session"), "0.1.0");
}

TEST(RecordingFile, MetaHoldsSchemaVersionAndWhetherTheRecorderClosedIt) {
  RSMS_VERIFIES("LLR-REC-002");
  TempDir dir;
  write_recording(dir.file("closed.sqlite"), 3, true);
  write_recording(dir.file("open.sqlite"), 3, false);  // as if killed: never closed
  EXPECT_EQ(rec::RecordingReader(dir.file("closed.sqlite")).meta().at("schema_version"),
            std::to_string(rec::kSchemaVersion));
  EXPECT_EQ(rec::kSchemaVersion, 2);  // 2: frame flags (a version 1 file is refused, not misread)
  EXPECT_EQ(rec::RecordingReader(dir.file("closed.sqlite")).meta().at("recorder_state"), "closed");
  EXPECT_EQ(rec::RecordingReader(dir.file("open.sqlite")).meta().at("recorder_state"), "recording");
}

TEST(RecordingFile, AnotherSchemaVersionOrAForeignFileIsRefusedNamingTheFile) {
  RSMS_VERIFIES("LLR-REC-002");
  TempDir dir;
  {
    rec::RecordingWriter other(dir.file("w.sqlite"), {});
    other.set_meta("schema_version", "99");
  }
  try {
    rec::RecordingReader reader(dir.file("w.sqlite"));
    FAIL() << "schema version 99 was accepted";
  } catch (const rec::RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("w.sqlite")), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
  std::ofstream(dir.file("junk.sqlite")) << "not a database at all, just text that is long enough to be a header";
  EXPECT_THROW(rec::RecordingReader(dir.file("junk.sqlite")), rec::RecordingError);
  EXPECT_THROW(rec::RecordingReader(dir.file("absent.sqlite")), rec::RecordingError);
}

TEST(RecordingFile, AnExistingFileIsRefusedUnlessOverwriteIsAsked) {
  RSMS_VERIFIES("LLR-REC-006");
  TempDir dir;
  write_recording(dir.file("r.sqlite"), 5);
  try {
    rec::RecordingWriter writer(dir.file("r.sqlite"), {});
    FAIL() << "an existing recording was overwritten";
  } catch (const rec::RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("r.sqlite")), std::string::npos) << e.what();
  }
  EXPECT_EQ(rec::RecordingReader(dir.file("r.sqlite")).row_counts()[1], 5u);  // untouched
  rec::WriterOptions force;
  force.overwrite = true;
  { rec::RecordingWriter writer(dir.file("r.sqlite"), force); }
  EXPECT_EQ(rec::RecordingReader(dir.file("r.sqlite")).row_counts()[1], 0u);
}

TEST(RecordingFile, WalModeAndBatchesCommittedByTheirAge) {
  RSMS_VERIFIES("LLR-REC-003");
  TempDir dir;
  const std::string path = dir.file("b.sqlite");
  rec::WriterOptions options;
  options.commit_interval = std::chrono::milliseconds(250);
  rec::RecordingWriter writer(path, options);
  rec::RecordingReader observer(path);  // a second connection sees only committed rows
  EXPECT_EQ(observer.database().query_text("PRAGMA journal_mode"), "wal");
  auto visible = [&] { return observer.row_counts()[static_cast<std::size_t>(rec::Topic::kBladeState)]; };

  writer.append({0, rsms::test::blade_state_sample(0)}, 0);
  writer.append({1, rsms::test::blade_state_sample(1)}, 100 * kMs);
  EXPECT_EQ(writer.commits(), 0u);
  EXPECT_EQ(visible(), 0u);                                          // the batch is open
  writer.append({2, rsms::test::blade_state_sample(2)}, 250 * kMs);  // the batch is 250 ms old: committed
  EXPECT_EQ(writer.commits(), 1u);
  EXPECT_EQ(visible(), 3u);
  writer.append({3, rsms::test::blade_state_sample(3)}, 300 * kMs);
  writer.poll(400 * kMs);
  EXPECT_EQ(visible(), 3u);  // 100 ms old: still open
  writer.poll(550 * kMs);
  EXPECT_EQ(visible(), 4u);  // idle, but 250 ms old: committed by poll
  EXPECT_EQ(writer.rows()[static_cast<std::size_t>(rec::Topic::kBladeState)], 4u);
}

TEST(Recorder, WritesEverythingOfferedAndCountsWhatAFullQueueDrops) {
  RSMS_VERIFIES("LLR-REC-004");
  TempDir dir;
  {
    rec::Recorder recorder(std::make_unique<rec::RecordingWriter>(dir.file("q.sqlite"), rec::WriterOptions{}));
    for (std::uint64_t i = 0; i < 500; ++i) {
      EXPECT_TRUE(recorder.offer({static_cast<std::int64_t>(i), rsms::test::blade_state_sample(i)}));
    }
    recorder.stop();
    const auto stats = recorder.stats();
    EXPECT_EQ(stats.rows[1], 500u);
    EXPECT_EQ(stats.received[1], 500u);
    EXPECT_EQ(stats.dropped[1], 0u);
    EXPECT_FALSE(recorder.offer({0, rsms::test::health_sample(0)}));  // stopped: refused and counted
    EXPECT_EQ(recorder.stats().dropped[3], 1u);
  }
  EXPECT_EQ(rec::RecordingReader(dir.file("q.sqlite")).row_counts()[1], 500u);
  EXPECT_EQ(rec::RecordingReader(dir.file("q.sqlite")).meta().at("recorder_state"), "closed");
  // A queue with no room at all drops every sample, counted per topic, without waiting.
  rec::Recorder full(std::make_unique<rec::RecordingWriter>(dir.file("full.sqlite"), rec::WriterOptions{}), 0);
  EXPECT_FALSE(full.offer({0, rsms::test::centroids_sample(0)}));
  EXPECT_FALSE(full.offer({0, rsms::test::centroids_sample(1)}));
  EXPECT_EQ(full.stats().dropped[0], 2u);
  EXPECT_EQ(full.stats().received[0], 2u);
}

TEST(CsvExport, OneFilePerTopicWithHeaderAndExactValues) {
  RSMS_VERIFIES("LLR-REC-009");
  TempDir dir;
  write_recording(dir.file("r.sqlite"), 10);
  const auto result = rec::export_csv(dir.file("r.sqlite"), dir.file("csv"));
  EXPECT_EQ(result.rows[1], 10u);
  const auto lines = lines_of(read_file(dir.file("csv/BladeState.csv")));
  ASSERT_EQ(lines.size(), 11u);
  EXPECT_EQ(lines[0].rfind("rec_seq,recv_time_ns,blade_id,seq_no,revolution,k,azimuth_deg", 0), 0u) << lines[0];
  EXPECT_EQ(lines[0].find("cdr"), std::string::npos);
  // seq 1: lag -1/3 + 1e-3 and flap 2/3 + 1e-7 with 17 digits read back to the same doubles.
  const auto expected = rsms::test::blade_state_sample(1);
  std::vector<std::string> fields;
  std::stringstream row(lines[2]);
  for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
  ASSERT_GE(fields.size(), 12u);
  EXPECT_EQ(fields[3], "1");
  EXPECT_EQ(std::stod(fields[9]), expected.lag_deg());
  EXPECT_EQ(std::stod(fields[10]), expected.flap_deg());
  // A reason with a comma and quotes is one quoted field (seq 0 is RECOVERED).
  EXPECT_NE(lines[1].find("\"disk C dropped, residual 0.41 mm, \"\"spurious\"\"\""), std::string::npos) << lines[1];
  // The session's multi-line texts stay one quoted field each.
  const std::string session = read_file(dir.file("csv/SessionConfiguration.csv"));
  EXPECT_NE(session.find("\"%YAML:1.0\nimage_width: 640\n\""), std::string::npos) << session;
  EXPECT_EQ(lines_of(read_file(dir.file("csv/StereoCentroids.csv"))).size(), 11u);
  EXPECT_EQ(lines_of(read_file(dir.file("csv/HealthStatus.csv"))).size(), 2u);
}
