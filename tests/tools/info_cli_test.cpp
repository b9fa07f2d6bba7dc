// rsms info as a real process on real SQLite recordings written by the recorder library (tools/recording):
// the report and its JSON (read back as values), and the refusals that name the file.
// Also: the schema version tools/docs/recording.md states is the one the code writes.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"
#include "tests/tools/recording/test_samples.hpp"
#include "tools/recording/recording_schema.hpp"
#include "tools/recording/recording_writer.hpp"

namespace rec = rsms::recording;
using rsms::test::run_process;
using rsms::test::TempDir;

namespace {

// 1 session, 10 StereoCentroids, 12 BladeState, 2 RotorHarmonics, 1 HealthStatus; arrivals 10 ms apart from
// 1 s, the last at 1.25 s.
void write_recording(const std::string& path) {
  rec::RecordingWriter writer(path, rec::WriterOptions{});
  std::int64_t t = 1'000'000'000;
  const auto add = [&](rec::RecordedSample sample) {
    writer.append(rec::Arrival{t, std::move(sample)}, t);
    t += 10'000'000;
  };
  add(rsms::test::session_sample("%YAML:1.0\nimage_width: 640\nimage_height: 480\n",
                                 "%YAML:1.0\npattern: \"C\"\nL1_mm: 40.\n"));
  for (std::uint64_t i = 0; i < 12; ++i) {
    if (i < 10) add(rsms::test::centroids_sample(i));
    add(rsms::test::blade_state_sample(i));
  }
  add(rsms::test::harmonics_sample(0));
  add(rsms::test::harmonics_sample(1));
  add(rsms::test::health_sample(0));
  writer.close();
}

}  // namespace

TEST(InfoCli, ReportsRowsPerTopicSchemaVersionTimesAndTheSessionIdentity) {
  RSMS_VERIFIES("LLR-CLI-050", "LLR-CLI-051");
  TempDir dir;
  const std::string file = dir.file("run.sqlite");
  write_recording(file);
  const std::string json = dir.file("info.json");
  const auto r = run_process(RSMS_CLI_PATH, {"info", file, "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string& out = r.output;
  EXPECT_NE(out.find("Schema version:  " + std::to_string(rec::kSchemaVersion) + "\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Recorder state:  closed\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Duration:        0.250 s\n"), std::string::npos) << out;
  EXPECT_NE(out.find("First arrival:   1000000000 ns\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Last arrival:    1250000000 ns"), std::string::npos) << out;
  EXPECT_NE(out.find("Rows:            26\n"), std::string::npos) << out;
  for (const char* row : {"StereoCentroids +10 ", "BladeState +12 ", "RotorHarmonics +2 ", "HealthStatus +1\n",
                          "SessionConfiguration +1\n"}) {
    EXPECT_TRUE(std::regex_search(out, std::regex(std::string("\n  ") + row))) << row << "\n" << out;
  }
  EXPECT_NE(out.find("rsms-test: rsms 0.1.0 (revision abc123), started 2023-11-14T22:13:20Z, 7 triggers/rev, "
                     "nominal rpm 293.000"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("calibration: image_width 640, image_height 480, 45 bytes, digest "), std::string::npos) << out;
  EXPECT_NE(out.find("target:      pattern C, L1_mm 40., 34 bytes, digest "), std::string::npos) << out;

  // The JSON says the same, and is JSON (read by a real parser).
  const nlohmann::json j = rsms::test::read_json_file(json);
  EXPECT_EQ(j.at("schema_version").get<std::string>(), std::to_string(rec::kSchemaVersion));
  EXPECT_EQ(j.at("rows_total").get<long long>(), 26);
  EXPECT_EQ(j.at("duration_s").get<double>(), 0.25);
  EXPECT_EQ(j.at("rows"), nlohmann::json::parse(R"({"StereoCentroids": 10, "BladeState": 12, "RotorHarmonics": 2,
                                                    "HealthStatus": 1, "SessionConfiguration": 1})"));
  EXPECT_EQ(j.at("first_recv_time_ns").get<long long>(), 1000000000);
  EXPECT_EQ(j.at("last_recv_time_ns").get<long long>(), 1250000000);
  EXPECT_EQ(j.at("meta").at("recorder_state").get<std::string>(), "closed");
  ASSERT_EQ(j.at("sessions").size(), 1u);
  const nlohmann::json& s = j.at("sessions").at(0);
  EXPECT_EQ(s.at("session_name").get<std::string>(), "rsms-test");
  EXPECT_EQ(s.at("source_revision").get<std::string>(), "abc123");
  EXPECT_EQ(s.at("triggers_per_rev").get<int>(), 7);
  EXPECT_EQ(s.at("nominal_rpm").get<double>(), 293.0);
  EXPECT_EQ(s.at("calibration").at("image_width").get<std::string>(), "640");
  EXPECT_EQ(s.at("target").at("pattern").get<std::string>(), "C");
  EXPECT_EQ(s.at("target").at("digest").get<std::string>().size(), 16u);
  for (const nlohmann::json& t : j.at("topics")) EXPECT_GT(t.at("rows").get<long long>(), 0) << t;

  // --json - : the JSON alone on standard output.
  const auto only_json = run_process(RSMS_CLI_PATH, {"info", file, "--json", "-"});
  ASSERT_EQ(only_json.exit_code, 0) << only_json.output;
  EXPECT_EQ(only_json.output, rsms::test::read_text_file(json));
}

TEST(InfoCli, RefusesAMissingFileAFileThatIsNotARecordingAndANewerSchemaNamingTheFile) {
  RSMS_VERIFIES("LLR-CLI-052", "LLR-CLI-002");
  TempDir dir;
  const std::string missing = dir.file("none.sqlite");
  const auto r_missing = run_process(RSMS_CLI_PATH, {"info", missing});
  EXPECT_EQ(r_missing.exit_code, 2) << r_missing.output;
  EXPECT_NE(r_missing.output.find("no such file '" + missing + "'"), std::string::npos) << r_missing.output;

  const std::string text = dir.file("notes.txt");
  std::ofstream(text) << "flight 12: rotor track and balance\n";
  const auto r_text = run_process(RSMS_CLI_PATH, {"info", text});
  EXPECT_EQ(r_text.exit_code, 1) << r_text.output;
  EXPECT_NE(r_text.output.find("rsms info: " + text + ": not an RSMS recording"), std::string::npos) << r_text.output;

  const std::string newer = dir.file("newer.sqlite");
  {
    rec::RecordingWriter writer(newer, rec::WriterOptions{});
    writer.set_meta("schema_version", std::to_string(rec::kSchemaVersion + 1));
    writer.close();
  }
  const auto r_newer = run_process(RSMS_CLI_PATH, {"info", newer});
  EXPECT_EQ(r_newer.exit_code, 1) << r_newer.output;
  EXPECT_NE(r_newer.output.find(newer + ": recording schema version '" + std::to_string(rec::kSchemaVersion + 1) +
                                "', this rsms reads version " + std::to_string(rec::kSchemaVersion)),
            std::string::npos)
      << r_newer.output;
}

TEST(RecordingDoc, StatesTheSchemaVersionTheCodeWrites) {
  RSMS_VERIFIES("LLR-CLI-053");
  const std::string doc = rsms::test::read_text_file(RSMS_RECORDING_DOC);
  ASSERT_FALSE(doc.empty()) << RSMS_RECORDING_DOC;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(doc, m, std::regex(R"(## Schema \(version ([0-9]+)\))"))) << RSMS_RECORDING_DOC;
  EXPECT_EQ(std::stoi(m[1]), rec::kSchemaVersion) << RSMS_RECORDING_DOC << " states another schema version";
  ASSERT_TRUE(std::regex_search(doc, m, std::regex(R"(`schema_version` \(([0-9]+);)"))) << RSMS_RECORDING_DOC;
  EXPECT_EQ(std::stoi(m[1]), rec::kSchemaVersion) << RSMS_RECORDING_DOC << ": the meta table's schema_version";
}
