// The simulated smart camera on a real pseudo-terminal: real frames with its own counter, seeded faults, the
// ground-truth log; the projected blob source and the 1/rev sensor. I/O waits are bounded; nothing sleeps.
#include "simulation/simulated_camera.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <functional>
#include <numbers>
#include <vector>

#include "simulation/projected_blob_source.hpp"
#include "simulation/rotor_pulse_source.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace std::chrono_literals;
using rsms::acquisition::CameraFrame;
using rsms::acquisition::FrameDecoder;
using rsms::acquisition::Trigger;
using namespace rsms::simulation;

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char templ[] = "/tmp/rsms-simcam-XXXXXX";
    path = mkdtemp(templ);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

bool run_until(boost::asio::io_context& io, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    io.restart();
    io.run_for(2ms);
  }
  return done();
}

void three_blobs(const Trigger& t, std::uint8_t camera, CameraFrame& f) {
  f.blob_count = 3;
  for (int i = 0; i < 3; ++i) {
    f.blobs[i] = {100.0F + static_cast<float>(t.seq_no % 500) + 0.3F * static_cast<float>(i),
                  200.0F + camera + 0.7F * static_cast<float>(i), 120.0F + static_cast<float>(i)};
  }
}

// Opens the camera's symlink like the acquisition would and decodes whatever it reads.
struct Reader {
  int fd = -1;
  std::vector<CameraFrame> frames;
  FrameDecoder decoder{[this](const CameraFrame& f) { frames.push_back(f); }};
  explicit Reader(const std::string& path) { fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK); }
  ~Reader() {
    if (fd >= 0) ::close(fd);
  }
  void poll() {
    std::byte buf[4096];
    for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) decoder.feed({buf, static_cast<std::size_t>(n)});
  }
};

TEST(SimulatedCamera, WritesRealFramesIntoAPtyWithItsOwnCounterAndTheTriggerIndex) {
  RSMS_VERIFIES("LLR-SIM-020", "LLR-SIM-022");
  TempDir dir;
  boost::asio::io_context io;
  SimulatedCameraConfig c;
  c.camera_id = 1;
  c.device_path = (dir.path / "cam").string();
  c.processing_delay = 1ms;
  c.first_frame_counter = 1000;
  SimulatedCamera camera(io, c, three_blobs);
  camera.start();
  ASSERT_TRUE(std::filesystem::is_symlink(c.device_path));
  Reader reader(c.device_path);
  ASSERT_GE(reader.fd, 0);
  for (std::uint64_t seq = 0; seq < 20; ++seq) {
    Trigger t;
    t.seq_no = seq;
    t.k = static_cast<std::uint16_t>(seq % 7);
    camera.on_trigger(t);
  }
  ASSERT_TRUE(run_until(io, [&] {
    reader.poll();
    return reader.frames.size() >= 20;
  }));
  for (std::uint32_t i = 0; i < 20; ++i) {
    const CameraFrame& f = reader.frames[i];
    EXPECT_EQ(f.camera_id, 1);
    EXPECT_EQ(f.frame_counter, 1000 + i);
    EXPECT_EQ(f.trigger_index, i % 7);
    const auto logged = camera.log().find(1000 + i);
    ASSERT_TRUE(logged.has_value());
    EXPECT_EQ(logged->status, SentStatus::kSent);
    EXPECT_EQ(logged->frame, f);  // the log holds exactly what a correct decoder returns
  }
  EXPECT_EQ(camera.log().counters().sent, 20U);
  EXPECT_EQ(reader.decoder.counters().frames_rejected(), 0U);
  camera.stop();
  run_until(io, [&] { return !std::filesystem::exists(c.device_path); });
  EXPECT_FALSE(std::filesystem::is_symlink(c.device_path));
}

TEST(SimulatedCamera, InjectsSeededBitFlipsAndDropsAndKnowsWhichFramesItDamaged) {
  RSMS_VERIFIES("LLR-SIM-021", "LLR-SIM-022");
  TempDir dir;
  std::vector<std::vector<std::uint32_t>> accepted_runs;
  for (int run = 0; run < 2; ++run) {  // the same seed twice: the same faults
    boost::asio::io_context io;
    SimulatedCameraConfig c;
    c.device_path = (dir.path / ("cam" + std::to_string(run))).string();
    c.processing_delay = 0ms;
    c.faults = {5e-3, 0.05, 42};
    SimulatedCamera camera(io, c, three_blobs);
    camera.start();
    Reader reader(c.device_path);
    for (std::uint64_t seq = 0; seq < 400; ++seq) {
      Trigger t;
      t.seq_no = seq;
      t.k = static_cast<std::uint16_t>(seq % 7);
      camera.on_trigger(t);
    }
    const auto sent = [&] { return camera.log().counters(); };
    ASSERT_TRUE(run_until(io, [&] {
      reader.poll();
      const auto s = sent();
      return s.triggers == 400 && s.bytes_written == s.sent * 31;  // 13 + 3 x 6 bytes per frame
    }));
    run_until(io, [&] {
      reader.poll();
      return reader.frames.size() >= sent().sent - sent().corrupted;
    });
    reader.decoder.flush();
    const auto s = sent();
    EXPECT_EQ(s.sent + s.dropped, 400U);
    EXPECT_GT(s.dropped, 5U);
    EXPECT_GT(s.corrupted, 20U);  // 31-byte frames, 5e-3 per byte: about 14 %
    EXPECT_GE(s.bits_flipped, s.corrupted);
    EXPECT_EQ(reader.frames.size(), s.sent - s.corrupted);  // every damaged frame rejected, every intact one found
    std::vector<std::uint32_t> counters;
    for (const auto& f : reader.frames) {
      const auto logged = camera.log().find(f.frame_counter);
      ASSERT_TRUE(logged.has_value());
      EXPECT_FALSE(logged->corrupted);
      EXPECT_EQ(logged->frame, f);
      counters.push_back(f.frame_counter);
    }
    accepted_runs.push_back(counters);
    camera.stop();
    io.restart();
    io.run_for(20ms);
  }
  EXPECT_EQ(accepted_runs[0], accepted_runs[1]);
}

TEST(ProjectedBlobSource, UsesTheTrueAzimuthAtTheTriggerAndTheSameNoiseForBothCameras) {
  RSMS_VERIFIES("LLR-SIM-023");
  const std::chrono::nanoseconds t0{1'000'000'000};
  RotorSpeedProfile profile(300.0);  // 5 rev/s: a quarter turn every 50 ms
  ProjectedBlobSource source(default_virtual_installation(), rsms::estimation::Pattern::C, BladeMotion{}, profile, t0,
                             0.05, 3);
  EXPECT_NEAR(source.true_azimuth_deg(t0 + 50ms), 90.0, 1e-9);
  EXPECT_NEAR(source.true_azimuth_deg(t0 + 250ms), 90.0, 1e-9);  // wrapped to [0, 360)
  Trigger t;
  t.seq_no = 17;
  t.time = t0 + 50ms;
  CameraFrame a, b, right;
  source(t, 0, a);
  source(t, 0, b);
  source(t, 1, right);
  EXPECT_EQ(a.blob_count, 8);
  EXPECT_EQ(right.blob_count, 8);
  EXPECT_EQ(a, b);  // a function of the trigger only
  Trigger later = t;
  later.time = t0 + 60ms;  // 18 deg further: the blade pose moved
  CameraFrame moved;
  source(later, 0, moved);
  EXPECT_NE(moved, a);
}

TEST(RotorPulseSource, DeliversThePulsesAtTheExactTimesTheRotorCrossesAWholeTurn) {
  RSMS_VERIFIES("LLR-SIM-023");
  boost::asio::io_context io;
  const auto t0 =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch());
  RotorSpeedProfile profile(6000.0);  // 100 rev/s
  std::vector<std::chrono::nanoseconds> pulses;
  RotorPulseSource source(io, profile, t0, [&](std::chrono::nanoseconds t) { pulses.push_back(t); });
  source.start();
  ASSERT_TRUE(run_until(io, [&] { return pulses.size() >= 5; }));
  source.stop();
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(pulses[i], t0 + profile.time_at_azimuth(2 * std::numbers::pi * static_cast<double>(i + 1)));
  }
}

}  // namespace
