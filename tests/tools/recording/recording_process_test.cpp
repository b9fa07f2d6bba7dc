// rsms record, replay and export as real processes on a real Fast DDS bus: a domain and partition of this
// test process's own, loopback UDP only. Waits are bounded; nothing here measures speed.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/estimation_stage.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "components/estimation/target_file.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/tools/recording/background_process.hpp"
#include "tests/tools/recording/test_samples.hpp"
#include "tools/recording/recorder.hpp"
#include "tools/recording/recording_reader.hpp"
#include "tools/recording/recording_writer.hpp"
#include "tools/recording/reprocess.hpp"

using namespace std::chrono_literals;
namespace rec = rsms::recording;
using rsms::test::BackgroundProcess;
using rsms::test::TempDir;

namespace {

int test_domain() { return 60 + static_cast<int>(getpid() % 150); }
std::string test_partition() {
  return "rsms-rec-test-" + std::to_string(getpid()) + "-" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

rsms::dds::ParticipantOptions test_options(const char* name) {
  rsms::dds::ParticipantOptions options;
  options.domain_id = test_domain();
  options.partition = test_partition();
  options.name = name;
  return options;
}

std::vector<std::string> bus_args() {
  return {"--domain", std::to_string(test_domain()), "--partition", test_partition()};
}

template <typename Predicate>
bool eventually(Predicate done, std::chrono::milliseconds bound = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + bound;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The five topics' writers of a stand-in for `rsms run`.
struct Publishers {
  rsms::dds::DdsParticipant participant{test_options("test-publisher")};
  rsms::dds::TypedWriter<rsms::StereoCentroidsPubSubType> centroids{participant, rsms::dds::kStereoCentroidsTopic};
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> blade_state{participant, rsms::dds::kBladeStateTopic, 10};
  rsms::dds::TypedWriter<rsms::RotorHarmonicsPubSubType> harmonics{participant, rsms::dds::kRotorHarmonicsTopic};
  rsms::dds::TypedWriter<rsms::HealthStatusPubSubType> health{participant, rsms::dds::kHealthStatusTopic};
  rsms::dds::TypedWriter<rsms::SessionConfigurationPubSubType> session{participant,
                                                                       rsms::dds::kSessionConfigurationTopic};
  bool all_matched() {
    return centroids.matched_readers() >= 1 && blade_state.matched_readers() >= 1 && harmonics.matched_readers() >= 1 &&
           health.matched_readers() >= 1 && session.matched_readers() >= 1;
  }
  template <typename Writer>
  static bool acked(Writer& w) {
    return w.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  bool all_acknowledged() {
    return acked(centroids) && acked(blade_state) && acked(harmonics) && acked(health) && acked(session);
  }
};

// A subscriber to every topic that keeps what it receives (handlers only append under a lock).
struct Inbox {
  std::mutex mutex;
  std::vector<rec::Arrival> arrivals;
  std::array<std::size_t, rec::kTopicCount> counts{};

  template <typename PubSubType>
  typename rsms::dds::TypedReader<PubSubType>::Handlers handlers() {
    return {[this](typename PubSubType::type&& s) {
              const std::lock_guard lock(mutex);
              const rec::RecordedSample sample(std::move(s));
              ++counts[sample.index()];
              arrivals.push_back({0, sample});
            },
            {}};
  }
  std::size_t count(rec::Topic t) {
    const std::lock_guard lock(mutex);
    return counts[static_cast<std::size_t>(t)];
  }
  template <typename Sample>
  std::vector<Sample> all() {
    const std::lock_guard lock(mutex);
    std::vector<Sample> out;
    for (const auto& a : arrivals) {
      if (const auto* s = std::get_if<Sample>(&a.sample)) out.push_back(*s);
    }
    return out;
  }
};

struct Subscribers {
  Inbox inbox;
  rsms::dds::DdsParticipant participant{test_options("test-subscriber")};
  rsms::dds::TypedReader<rsms::StereoCentroidsPubSubType> centroids{participant, rsms::dds::kStereoCentroidsTopic,
                                                                    inbox.handlers<rsms::StereoCentroidsPubSubType>()};
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> blade_state{participant, rsms::dds::kBladeStateTopic,
                                                                 inbox.handlers<rsms::BladeStatePubSubType>()};
  rsms::dds::TypedReader<rsms::RotorHarmonicsPubSubType> harmonics{participant, rsms::dds::kRotorHarmonicsTopic,
                                                                   inbox.handlers<rsms::RotorHarmonicsPubSubType>()};
  rsms::dds::TypedReader<rsms::HealthStatusPubSubType> health{participant, rsms::dds::kHealthStatusTopic,
                                                              inbox.handlers<rsms::HealthStatusPubSubType>()};
  rsms::dds::TypedReader<rsms::SessionConfigurationPubSubType> session{
      participant, rsms::dds::kSessionConfigurationTopic, inbox.handlers<rsms::SessionConfigurationPubSubType>()};
};

// Starts `rsms record` and waits until its readers have matched the publishers.
std::unique_ptr<BackgroundProcess> start_recorder(const TempDir& dir, Publishers& pub, std::vector<std::string> extra) {
  std::vector<std::string> args{"record", "--out", dir.file("rec.sqlite"), "--progress-interval", "1"};
  for (auto& a : bus_args()) args.push_back(a);
  for (auto& a : extra) args.push_back(a);
  auto child = std::make_unique<BackgroundProcess>(RSMS_CLI_PATH, args, dir.file("record.log"));
  // Both sides of discovery: our writers see its readers, and its readers see our writers (it says so);
  // a VOLATILE reader that has not yet matched a writer would miss the first samples.
  EXPECT_TRUE(eventually([&] { return pub.all_matched(); }, 20s)) << child->output();
  EXPECT_TRUE(eventually([&] { return child->output().find("publishers on 5 of 5 topics") != std::string::npos; }, 20s))
      << child->output();
  return child;
}

}  // namespace

TEST(RecordProcess, RecordsEverySamplePublishedAndSummarisesRowsPerTopic) {
  RSMS_VERIFIES("LLR-REC-005", "LLR-REC-001", "LLR-REC-010");
  const auto shm_before = rsms::test::fastdds_shm_files();
  TempDir dir;
  Publishers pub;
  ASSERT_TRUE(pub.session.write(rsms::test::session_sample()));  // before the recorder: TRANSIENT_LOCAL
  auto recorder = start_recorder(dir, pub, {"--json", dir.file("summary.json")});
  for (std::uint64_t i = 0; i < 60; ++i) {
    ASSERT_TRUE(pub.centroids.write(rsms::test::centroids_sample(i)));
    ASSERT_TRUE(pub.blade_state.write(rsms::test::blade_state_sample(i)));
    if (i % 7 == 6) {
      ASSERT_TRUE(pub.harmonics.write(rsms::test::harmonics_sample(static_cast<std::uint32_t>(i / 7))));
    }
    if (i % 20 == 0) {
      ASSERT_TRUE(pub.health.write(rsms::test::health_sample(i / 20)));
    }
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(pub.all_acknowledged());  // the recorder's readers have every sample
  recorder->signal(SIGTERM);
  const auto rc = recorder->wait(20s);
  ASSERT_TRUE(rc.has_value()) << recorder->output();
  EXPECT_EQ(*rc, 0) << recorder->output();
  const std::string out = recorder->output();
  EXPECT_NE(out.find("stopped by SIGTERM"), std::string::npos) << out;
  EXPECT_NE(out.find("rows written StereoCentroids 60, BladeState 60, RotorHarmonics 8, HealthStatus 3, "
                     "SessionConfiguration 1"),
            std::string::npos)
      << out;
  const nlohmann::json json = rsms::test::read_json_file(dir.file("summary.json"));
  EXPECT_EQ(json.at("rows"), nlohmann::json::parse(R"({"StereoCentroids": 60, "BladeState": 60, "RotorHarmonics": 8,
                                                       "HealthStatus": 3, "SessionConfiguration": 1})"))
      << json;
  EXPECT_EQ(json.at("stopped_by").get<std::string>(), "SIGTERM") << json;

  rec::RecordingReader reader(dir.file("rec.sqlite"));
  EXPECT_EQ(reader.meta().at("recorder_state"), "closed");
  const auto states = reader.all<rsms::BladeState>();
  ASSERT_EQ(states.size(), 60u);
  for (std::uint64_t i = 0; i < 60; ++i) EXPECT_TRUE(states[i] == rsms::test::blade_state_sample(i)) << i;
  const auto centroids = reader.all<rsms::StereoCentroids>();
  ASSERT_EQ(centroids.size(), 60u);
  EXPECT_TRUE(centroids[33] == rsms::test::centroids_sample(33));
  const auto sessions = reader.all<rsms::SessionConfiguration>();
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_TRUE(sessions[0] == rsms::test::session_sample());
  EXPECT_EQ(rsms::test::new_fastdds_shm_files(shm_before), std::set<std::string>{});
}

TEST(RecordProcess, StopsByItselfAfterDuration) {
  RSMS_VERIFIES("LLR-REC-005");
  TempDir dir;
  std::vector<std::string> args{"record", "--out", dir.file("d.sqlite"), "--duration", "0.5"};
  for (auto& a : bus_args()) args.push_back(a);
  BackgroundProcess recorder(RSMS_CLI_PATH, args, dir.file("record.log"));
  const auto rc = recorder.wait(20s);
  ASSERT_TRUE(rc.has_value()) << recorder.output();
  EXPECT_EQ(*rc, 0) << recorder.output();
  EXPECT_NE(recorder.output().find("stopped by duration"), std::string::npos) << recorder.output();
  EXPECT_EQ(rec::RecordingReader(dir.file("d.sqlite")).meta().at("recorder_state"), "closed");
}

TEST(RecordProcess, SigkillLosesAtMostTheLastSecond) {
  RSMS_VERIFIES("LLR-REC-003");
  TempDir dir;
  Publishers pub;
  auto recorder = start_recorder(dir, pub, {});
  // 100 samples/s for 3 s with known seq_no; the instant of each write is kept.
  using Clock = std::chrono::steady_clock;
  std::vector<Clock::time_point> written_at;
  const auto start = Clock::now();
  for (std::uint64_t i = 0; i < 300; ++i) {
    std::this_thread::sleep_until(start + i * 10ms);
    ASSERT_TRUE(pub.blade_state.write(rsms::test::blade_state_sample(i)));
    written_at.push_back(Clock::now());
  }
  recorder->signal(SIGKILL);
  const auto killed_at = Clock::now();
  const auto rc = recorder->wait(10s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 128 + SIGKILL);

  rec::RecordingReader reader(dir.file("rec.sqlite"));
  EXPECT_EQ(reader.meta().at("recorder_state"), "recording");  // it never got to close the file
  const auto states = reader.all<rsms::BladeState>();
  std::size_t last_second = 0;  // samples written within the last second before the kill
  for (const auto t : written_at) last_second += killed_at - t < 1s ? 1 : 0;
  const std::size_t lost = written_at.size() - states.size();
  std::cout << "[ measured ] SIGKILL after " << written_at.size() << " samples at 100/s: " << states.size()
            << " rows in the file, " << lost << " lost (allowed: the " << last_second << " of the last second)"
            << std::endl;
  EXPECT_LE(lost, last_second);
  for (std::size_t i = 0; i < states.size(); ++i) {  // what is there is the unbroken beginning
    ASSERT_EQ(states[i].seq_no(), i);
    EXPECT_TRUE(states[i] == rsms::test::blade_state_sample(i)) << i;
  }
}

TEST(RecordProcess, RefusesToOverwriteAnExistingFileUnlessForced) {
  RSMS_VERIFIES("LLR-REC-006");
  TempDir dir;
  std::ofstream(dir.file("rec.sqlite")) << "precious";
  auto args = std::vector<std::string>{"record", "--out", dir.file("rec.sqlite"), "--duration", "0.2"};
  for (auto& a : bus_args()) args.push_back(a);
  const auto refused = rsms::test::run_process(RSMS_CLI_PATH, args);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find(dir.file("rec.sqlite")), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  EXPECT_EQ(read_file(dir.file("rec.sqlite")), "precious");
  args.push_back("--force");
  const auto forced = rsms::test::run_process(RSMS_CLI_PATH, args);
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(rec::RecordingReader(dir.file("rec.sqlite")).meta().at("recorder_state"), "closed");
}

TEST(ReplayProcess, RepublishesWhatWasRecordedInOrder) {
  RSMS_VERIFIES("LLR-REC-007", "LLR-REC-010");
  const auto shm_before = rsms::test::fastdds_shm_files();
  TempDir dir;
  std::vector<rec::Arrival> written;
  {
    rec::RecordingWriter writer(dir.file("r.sqlite"), {});
    std::int64_t t = 1'000'000;
    written.push_back({t, rsms::test::session_sample()});
    for (std::uint64_t i = 0; i < 400; ++i) {  // more than any writer history: nothing may be overwritten
      written.push_back({t += 500'000, rsms::test::centroids_sample(i)});
      written.push_back({t += 100'000, rsms::test::blade_state_sample(i)});
      if (i % 7 == 6) written.push_back({t += 10'000, rsms::test::harmonics_sample(static_cast<std::uint32_t>(i / 7))});
      if (i % 100 == 0) written.push_back({t += 10'000, rsms::test::health_sample(i / 100)});
    }
    for (const auto& a : written) writer.append(a, a.recv_time_ns);
    writer.close();
  }
  {
    Subscribers sub;
    std::vector<std::string> args{"replay", dir.file("r.sqlite"),   "--as-fast-as-possible", "--wait-for-readers", "1",
                                  "--json", dir.file("replay.json")};
    for (auto& a : bus_args()) args.push_back(a);
    const auto r = rsms::test::run_process(RSMS_CLI_PATH, args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_TRUE(eventually([&] { return sub.inbox.count(rec::Topic::kBladeState) >= 400; }))
        << r.output << sub.inbox.count(rec::Topic::kBladeState) << " " << sub.inbox.count(rec::Topic::kStereoCentroids);
    ASSERT_TRUE(eventually([&] { return sub.inbox.count(rec::Topic::kStereoCentroids) >= 400; })) << r.output;
    const auto states = sub.inbox.all<rsms::BladeState>();
    ASSERT_EQ(states.size(), 400u);
    for (std::uint64_t i = 0; i < 400; ++i) EXPECT_TRUE(states[i] == rsms::test::blade_state_sample(i)) << i;
    const auto centroids = sub.inbox.all<rsms::StereoCentroids>();
    ASSERT_EQ(centroids.size(), 400u);
    for (std::uint64_t i = 0; i < 400; ++i) EXPECT_TRUE(centroids[i] == rsms::test::centroids_sample(i)) << i;
    EXPECT_EQ(sub.inbox.count(rec::Topic::kSessionConfiguration), 1u);
    EXPECT_EQ(sub.inbox.count(rec::Topic::kRotorHarmonics), 57u);
    EXPECT_TRUE(eventually([&] { return sub.inbox.count(rec::Topic::kHealthStatus) == 4u; }));
    const nlohmann::json replay = rsms::test::read_json_file(dir.file("replay.json"));
    EXPECT_EQ(replay.at("published").at("BladeState").get<long long>(), 400) << replay;
  }
  EXPECT_EQ(rsms::test::new_fastdds_shm_files(shm_before), std::set<std::string>{});
}

TEST(ReplayProcess, KeepsTheRecordedTimingScaledByTheRateFactor) {
  RSMS_VERIFIES("LLR-REC-007");
  TempDir dir;
  {
    rec::RecordingWriter writer(dir.file("t.sqlite"), {});
    // 10 samples 50 ms apart: 0.45 s as recorded, 0.9 s at rate factor 0.5.
    for (std::uint64_t i = 0; i < 10; ++i) {
      const auto t = static_cast<std::int64_t>(i) * 50'000'000;
      writer.append({t, rsms::test::blade_state_sample(i)}, t);
    }
    writer.close();
  }
  Subscribers sub;
  std::vector<std::int64_t> received_ns;
  std::mutex mutex;
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> timing(sub.participant, rsms::dds::kBladeStateTopic,
                                                            {[&](rsms::BladeState&&) {
                                                               const std::lock_guard lock(mutex);
                                                               received_ns.push_back(rec::steady_now_ns());
                                                             },
                                                             {}});
  std::vector<std::string> args{"replay", dir.file("t.sqlite"), "--rate-factor", "0.5", "--wait-for-readers", "2"};
  for (auto& a : bus_args()) args.push_back(a);
  const auto r = rsms::test::run_process(RSMS_CLI_PATH, args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(eventually([&] {
    const std::lock_guard lock(mutex);
    return received_ns.size() >= 10;
  }));
  EXPECT_EQ(sub.inbox.all<rsms::BladeState>().size(), 10u);
  // Only a lower bound, which a loaded machine cannot break (it can only stretch the span): at half speed the
  // 0.45 s recorded span takes 0.9 s; ignoring the factor would take 0.45 s. 0.7 s leaves room for the first
  // delivery arriving later than the others.
  const std::lock_guard lock(mutex);
  const double span_s = static_cast<double>(received_ns.back() - received_ns.front()) * 1e-9;
  EXPECT_GE(span_s, 0.7) << span_s;
}

TEST(ExportProcess, WritesOneCsvPerTopic) {
  RSMS_VERIFIES("LLR-REC-009");
  TempDir dir;
  {
    rec::RecordingWriter writer(dir.file("e.sqlite"), {});
    for (std::uint64_t i = 0; i < 5; ++i)
      writer.append({static_cast<std::int64_t>(i), rsms::test::blade_state_sample(i)}, 0);
    writer.append({9, rsms::test::session_sample()}, 0);
    writer.close();
  }
  const auto r = rsms::test::run_process(RSMS_CLI_PATH, {"export", dir.file("e.sqlite"), "--csv", dir.file("csv")});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("BladeState.csv: 5 rows"), std::string::npos) << r.output;
  for (const char* name : {"StereoCentroids", "BladeState", "RotorHarmonics", "HealthStatus", "SessionConfiguration"}) {
    const std::string text = read_file(dir.file(std::string("csv/") + name + ".csv"));
    EXPECT_EQ(text.rfind("rec_seq,recv_time_ns,", 0), 0u) << name;
  }
  const auto missing =
      rsms::test::run_process(RSMS_CLI_PATH, {"export", dir.file("nope.sqlite"), "--csv", dir.file("x")});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find(dir.file("nope.sqlite")), std::string::npos) << missing.output;
}

TEST(ExportProcess, RefusesToOverwriteTheCsvFilesWithoutForce) {
  RSMS_VERIFIES("LLR-CLI-063");
  TempDir dir;
  {
    rec::RecordingWriter writer(dir.file("f.sqlite"), {});
    writer.append({1, rsms::test::blade_state_sample(1)}, 0);
    writer.close();
  }
  std::filesystem::create_directories(dir.file("csv"));
  const std::string kept = dir.file("csv/BladeState.csv");
  std::ofstream(kept) << "an analyst's edits\n";
  const auto refused =
      rsms::test::run_process(RSMS_CLI_PATH, {"export", dir.file("f.sqlite"), "--csv", dir.file("csv")});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--csv: '" + kept + "' exists (use --force to overwrite)"), std::string::npos)
      << refused.output;
  EXPECT_EQ(read_file(kept), "an analyst's edits\n");
  EXPECT_FALSE(std::filesystem::exists(dir.file("csv/StereoCentroids.csv")));  // nothing written when refused
  const auto forced = rsms::test::run_process(
      RSMS_CLI_PATH, {"export", dir.file("f.sqlite"), "--csv", dir.file("csv"), "--force", "--quiet"});
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(read_file(kept).rfind("rec_seq,recv_time_ns,", 0), 0u);
  EXPECT_EQ(forced.output.find("rows"), std::string::npos) << forced.output;  // --quiet: no line per file
}

namespace {

// A recording as `rsms run` would leave it: the virtual installation's calibration and target in the session,
// centroids projected at varied poses (one with a spurious blob, one incomplete, one with too few blobs), and
// the BladeState the estimation stage gives for each of them.
// `rig_session`: the session as `rsms run` writes it (the virtual rig's description and the pattern) instead of
// calibration and target files.
void write_estimation_recording(const TempDir& dir, const std::string& path, int samples, bool rig_session = false) {
  namespace est = rsms::estimation;
  const auto rig = rsms::simulation::default_virtual_installation();
  const auto target = rsms::simulation::target_for(rig, est::Pattern::C);
  est::save_calibration(dir.file("calib.yaml"), rig.stereo);
  est::save_target(dir.file("target.yaml"), target);
  // The BladeState is what the estimation stage of `rsms run` publishes for each sample (NaN angles when
  // INVALID or MISSING included).
  est::EstimationStage stage(est::SampleEstimator(rig.stereo, target), 7);
  const rsms::simulation::CentroidProjector projector(rig.stereo, target);

  rec::RecordingWriter writer(path, {});
  std::int64_t t = 0;
  if (rig_session) {
    writer.append({t, rsms::test::session_sample(read_file(rsms::simulation::default_virtual_rig_path()),
                                                 "pattern: C\nL1_mm: 15\nL2_mm: 10\n")},
                  t);
  } else {
    writer.append(
        {t, rsms::test::session_sample(read_file(dir.file("calib.yaml")), read_file(dir.file("target.yaml")))}, t);
  }
  for (int i = 0; i < samples; ++i) {
    const double psi = 2.0 * M_PI * i / 7.0;
    const auto R = rsms::simulation::blade_rotation(1.0 + 2.0 * std::cos(psi), 4.0 + 3.0 * std::sin(psi),
                                                    -5.0 + 6.0 * std::cos(2 * psi));
    rsms::simulation::ProjectionOptions options;
    options.noise_sigma_px = 0.05;
    options.seed = static_cast<std::uint64_t>(i + 1);
    if (i == 3) options.fault = rsms::simulation::BlobFault::kSpurious;
    const auto sim = projector.project(R, Eigen::Vector3d(0.1, 0.0, -0.2), options);

    rsms::StereoCentroids c;
    c.blade_id(0);
    c.seq_no(static_cast<std::uint64_t>(i));
    c.k(static_cast<std::uint16_t>(i % 7));
    c.triggers_per_rev(7);
    c.complete(i != 5);
    c.left().received(true);
    c.right().received(i != 5);
    for (const auto& b : sim.left.blobs) {
      rsms::Blob blob;
      blob.x_px(static_cast<float>(b.uv.x()));
      blob.y_px(static_cast<float>(b.uv.y()));
      blob.area_px(static_cast<float>(b.area_px));
      c.left().blobs().push_back(blob);
    }
    if (i != 5) {
      for (const auto& b : sim.right.blobs) {
        rsms::Blob blob;
        blob.x_px(static_cast<float>(b.uv.x()));
        blob.y_px(static_cast<float>(b.uv.y()));
        blob.area_px(static_cast<float>(b.area_px));
        c.right().blobs().push_back(blob);
      }
    }
    if (i == 7) c.left().blobs().resize(3);  // too few blobs: INVALID
    // One statement per step: the order in which function arguments are evaluated is unspecified.
    t += 1000;
    writer.append({t, c}, t);
    const rsms::BladeState s = stage.process(c, t).state;
    t += 1000;
    writer.append({t, s}, t);
  }
  writer.close();
}

}  // namespace

TEST(ReplayProcess, ReprocessIsBitIdenticalRunToRunAndMatchesTheRecordedAngles) {
  RSMS_VERIFIES("LLR-REC-008");
  TempDir dir;
  write_estimation_recording(dir, dir.file("est.sqlite"), 40);
  const auto first = rsms::test::run_process(
      RSMS_CLI_PATH, {"replay", dir.file("est.sqlite"), "--reprocess", "--json", dir.file("first.json")});
  const auto second = rsms::test::run_process(
      RSMS_CLI_PATH, {"replay", dir.file("est.sqlite"), "--reprocess", "--json", dir.file("second.json")});
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const std::string a = read_file(dir.file("first.json"));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, read_file(dir.file("second.json")));  // bit-identical angles: 17 digits, same text
  const nlohmann::json j = rsms::test::parse_json(a, dir.file("first.json"));
  EXPECT_EQ(j.at("samples").get<long long>(), 40) << a.substr(0, 400);
  EXPECT_EQ(j.at("estimated").get<long long>(), 39) << a.substr(0, 400);
  EXPECT_EQ(j.at("incomplete").get<long long>(), 1) << a.substr(0, 400);
  EXPECT_EQ(j.at("compared").get<long long>(), 39) << a.substr(0, 400);
  EXPECT_EQ(j.at("identical").get<long long>(), 39) << a.substr(0, 400);
  EXPECT_EQ(j.at("differing").get<long long>(), 0) << a.substr(0, 400);
  EXPECT_EQ(j.at("status").at("RECOVERED").get<long long>(), 1) << a.substr(0, 400);
  EXPECT_EQ(j.at("status").at("INVALID").get<long long>(), 1) << a.substr(0, 400);
  EXPECT_EQ(j.at("results").size(), 40u) << a.substr(0, 400);
  EXPECT_NE(first.output.find("39 bit-identical"), std::string::npos) << first.output;
}

TEST(ReplayProcess, ReprocessReportsAnglesThatDifferFromTheRecording) {
  RSMS_VERIFIES("LLR-REC-008");
  TempDir dir;
  write_estimation_recording(dir, dir.file("est.sqlite"), 10);
  rec::RecordingReader original(dir.file("est.sqlite"));
  ASSERT_FALSE(original.all<rsms::BladeState>().empty());
  // Build a second recording whose BladeState 2 differs in the last bit of flap.
  {
    rec::RecordingWriter writer(dir.file("edited.sqlite"), {});
    std::int64_t t = 0;
    original.for_each_arrival([&](rec::Arrival&& a) {
      if (auto* s = std::get_if<rsms::BladeState>(&a.sample); s != nullptr && s->seq_no() == 2) {
        s->flap_deg(std::nextafter(s->flap_deg(), 1e9));
      }
      writer.append(a, t++);
      return true;
    });
    writer.close();
  }
  const auto r = rsms::test::run_process(RSMS_CLI_PATH, {"replay", dir.file("edited.sqlite"), "--reprocess"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("1 differing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("blade 0 seq 2"), std::string::npos) << r.output;
}

TEST(ReplayProcess, ReprocessRebuildsTheEstimatorFromAVirtualRigSession) {
  RSMS_VERIFIES("LLR-REC-008");
  TempDir dir;
  write_estimation_recording(dir, dir.file("rig.sqlite"), 14, true);
  const auto r = rsms::test::run_process(RSMS_CLI_PATH, {"replay", dir.file("rig.sqlite"), "--reprocess"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("13 compared, 13 bit-identical, 0 differing"), std::string::npos) << r.output;
}

TEST(ReplayProcess, ReprocessGivesTheSameResultsInTheSameOrderWithOneOrManyThreads) {
  RSMS_VERIFIES("LLR-REC-013", "LLR-REC-008");
  TempDir dir;
  // Several ranges of rows (with the spurious-blob, incomplete and INVALID samples in the first): what
  // matters is that order and bits do not depend on the number of threads.
  write_estimation_recording(dir, dir.file("est.sqlite"), 700);
  rec::RecordingReader reader(dir.file("est.sqlite"));
  const auto one = rec::reprocess_recording(reader, true, 1);
  const auto many = rec::reprocess_recording(reader, true, 4);
  ASSERT_EQ(one.samples, 700u);
  EXPECT_EQ(one.identical, one.compared);
  EXPECT_EQ(many.digest, one.digest);
  EXPECT_EQ(many.by_status, one.by_status);
  EXPECT_EQ(many.identical, one.identical);
  ASSERT_EQ(many.results.size(), one.results.size());
  for (std::size_t i = 0; i < one.results.size(); ++i) {
    ASSERT_EQ(many.results[i].seq_no, static_cast<std::uint64_t>(i));
    ASSERT_EQ(one.results[i].seq_no, static_cast<std::uint64_t>(i));
    EXPECT_EQ(rec::digest_estimate(0, 0, i, many.results[i].estimate),
              rec::digest_estimate(0, 0, i, one.results[i].estimate));
  }
  // And they are those of the plainest sequential loop: every row read back in order, estimated on this thread.
  const auto estimator = rec::estimator_from_session(reader);
  const auto rows = reader.all<rsms::StereoCentroids>();
  ASSERT_EQ(rows.size(), many.results.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& c = rows[i];
    ASSERT_EQ(many.results[i].blade_id, c.blade_id());
    ASSERT_EQ(many.results[i].seq_no, c.seq_no());
    const bool complete = c.complete() && c.left().received() && c.right().received();
    ASSERT_EQ(many.results[i].estimated, complete) << i;
    if (!complete) continue;
    const auto e =
        estimator.estimate(rec::to_estimator_blobs(c.left().blobs()), rec::to_estimator_blobs(c.right().blobs()));
    EXPECT_EQ(rec::digest_estimate(0, 0, i, many.results[i].estimate), rec::digest_estimate(0, 0, i, e)) << i;
  }
}
