// The simulated cameras fed from a recording: the source alone, then through real pseudo-terminals and the
// real acquisition component (SimulatedAcquisition), blob for blob.
#include "tools/recording/recorded_blob_source.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cmath>
#include <map>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/tools/recording/test_samples.hpp"
#include "tools/recording/recording_writer.hpp"
#include "tools/run/simulated_acquisition.hpp"

namespace {

namespace rec = rsms::recording;
using rsms::acquisition::CameraFrame;
using rsms::acquisition::Trigger;

constexpr int kRecorded = 20;

std::string write_centroids(const rsms::test::TempDir& dir) {
  const std::string path = dir.file("cameras.sqlite");
  rec::RecordingWriter writer(path, {});
  std::int64_t t = 1'000'000;
  for (int i = 0; i < kRecorded; ++i) {
    writer.append({t += 1'000'000, rsms::test::centroids_sample(static_cast<std::uint64_t>(i))}, t);
  }
  writer.close();
  return path;
}

Trigger trigger(std::uint64_t seq) {
  Trigger t;
  t.seq_no = seq;
  t.k = static_cast<std::uint16_t>(seq % 7);
  return t;
}

TEST(RecordedBlobSource, EachCameraSendsWhatItSentForTheSameRecordedTrigger) {
  RSMS_VERIFIES("LLR-REC-012");
  const rsms::test::TempDir dir;
  const rec::RecordedBlobSource source(write_centroids(dir), 1);
  EXPECT_EQ(source.size(), static_cast<std::size_t>(kRecorded));
  for (std::uint64_t seq : {0u, 3u, 9u, 19u, 23u}) {  // 23: the recording again from its 4th trigger
    const auto expected = rsms::test::centroids_sample(seq % kRecorded);
    for (std::uint8_t cam : {0, 1}) {
      CameraFrame f;
      source(trigger(seq), cam, f);
      const rsms::CameraCentroids& c = cam == 0 ? expected.left() : expected.right();
      SCOPED_TRACE("seq " + std::to_string(seq) + " camera " + std::to_string(cam));
      ASSERT_EQ(f.blob_count, c.received() ? c.blobs().size() : 0u);
      EXPECT_EQ(f.flags, c.received() ? c.frame_flags() : 0);
      for (std::size_t i = 0; i < f.blob_count; ++i) {
        EXPECT_EQ(f.blobs[i].x_px, c.blobs()[i].x_px());
        EXPECT_EQ(f.blobs[i].y_px, c.blobs()[i].y_px());
        EXPECT_EQ(f.blobs[i].area_px, c.blobs()[i].area_px());
      }
    }
  }
  try {
    rec::RecordedBlobSource wrong_blade(dir.file("cameras.sqlite"), 4);
    ADD_FAILURE() << "expected a refusal";
  } catch (const rec::RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("cameras.sqlite: no StereoCentroids of blade 4"), std::string::npos);
  }
}

// Recorded blobs go out again through the simulated cameras' pseudo-terminals and come back, paired by the
// real acquisition, within the camera link's 1/64 px step of what was recorded for the same seq no.
TEST(RecordedBlobSource, ARecordingIsFedThroughRealPtysAndTheAcquisitionAgain) {
  RSMS_VERIFIES("LLR-REC-012");
  const rsms::test::TempDir dir;
  auto source = std::make_shared<rec::RecordedBlobSource>(write_centroids(dir), 1);
  boost::asio::io_context io;
  rsms::tools::SimulatedAcquisitionOptions o;
  o.rpm = 2930.0;  // 342 triggers/s: a second gives several passes over the 20 recorded triggers
  o.processing_delay_ms = 2.0;
  o.blob_source = [source](const Trigger& t, std::uint8_t id, CameraFrame& f) { (*source)(t, id, f); };
  std::vector<rsms::StereoCentroids> out;
  rsms::tools::SimulatedAcquisition rig(io, o, [&](const rsms::StereoCentroids& s) { out.push_back(s); });
  rig.start();
  boost::asio::steady_timer stop(io);
  stop.expires_after(std::chrono::milliseconds(1500));
  bool done = false;
  stop.async_wait([&](const boost::system::error_code&) { rig.finish([&] { done = true; }); });
  while (!done && io.run_one_for(std::chrono::seconds(10))) {
  }
  ASSERT_TRUE(done);
  std::size_t compared = 0;
  for (const auto& s : out) {
    const auto expected = rsms::test::centroids_sample(s.seq_no() % kRecorded);
    if (!s.left().received()) continue;
    ASSERT_EQ(s.left().blobs().size(), expected.left().blobs().size()) << s.seq_no();
    EXPECT_EQ(s.left().frame_flags(), expected.left().frame_flags()) << s.seq_no();
    for (std::size_t i = 0; i < s.left().blobs().size(); ++i) {
      EXPECT_NEAR(s.left().blobs()[i].x_px(), expected.left().blobs()[i].x_px(), 1.0 / 128 + 1e-6) << s.seq_no();
      EXPECT_NEAR(s.left().blobs()[i].y_px(), expected.left().blobs()[i].y_px(), 1.0 / 128 + 1e-6) << s.seq_no();
    }
    if (!expected.right().received()) {
      EXPECT_TRUE(s.right().blobs().empty()) << s.seq_no();
    }
    ++compared;
  }
  EXPECT_GT(compared, static_cast<std::size_t>(3 * kRecorded));
}

// The same through the command line: `rsms acquisition --simulate --from-recording FILE` passes its checks;
// a file that is not a recording is refused naming it.
TEST(RecordedBlobSource, TheAcquisitionCommandFeedsItsCamerasFromARecording) {
  RSMS_VERIFIES("LLR-REC-012");
  const rsms::test::TempDir dir;
  const std::string path = write_centroids(dir);
  auto r = rsms::test::run_process(
      RSMS_CLI_PATH, {"acquisition", "--simulate", "--duration", "3", "--blade", "1", "--from-recording", path});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cameras fed from " + path + ": 20 recorded triggers"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("PASSED"), std::string::npos) << r.output;
  r = rsms::test::run_process(RSMS_CLI_PATH, {"acquisition", "--simulate", "--duration", "3", "--blade", "1",
                                              "--from-recording", dir.file("missing.sqlite")});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("missing.sqlite"), std::string::npos) << r.output;
}

}  // namespace
