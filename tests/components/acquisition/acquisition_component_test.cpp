// AcquisitionComponent on its own: configuration checks, and the UDP links (one frame per datagram) with the
// camera-id check, fed by a test "camera" that answers each trigger from the trigger output.
#include "components/acquisition/acquisition_component.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <functional>
#include <vector>

#include "simulation/rotor_pulse_source.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace std::chrono_literals;
using rsms::acquisition::AcquisitionComponent;
using rsms::acquisition::AcquisitionConfig;
using rsms::acquisition::CameraFrame;
using rsms::acquisition::CameraLinkKind;
using rsms::acquisition::Trigger;
namespace asio = boost::asio;

bool run_until(asio::io_context& io, const std::function<bool()>& done, std::chrono::seconds limit = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    io.restart();
    io.run_for(2ms);
  }
  return done();
}

TEST(AcquisitionComponent, RejectsAnInconsistentConfigurationNamingTheValue) {
  RSMS_VERIFIES("LLR-ACQ-018");
  AcquisitionConfig c;
  EXPECT_NE(validate(c).find("serial_devices"), std::string::npos);
  c.serial_devices = {"/dev/ttyA", "/dev/ttyA"};
  EXPECT_NE(validate(c).find("same device '/dev/ttyA'"), std::string::npos);
  c.serial_devices = {"/dev/ttyA", "/dev/ttyB"};
  EXPECT_EQ(validate(c), "");
  c.assembler.triggers_per_rev = 8;
  EXPECT_EQ(validate(c), "assembler.triggers_per_rev = 8 must equal trigger.triggers_per_rev = 7");
  c.assembler.triggers_per_rev = 7;
  c.idle_flush = -1ns;
  EXPECT_NE(validate(c).find("idle_flush = -1 ns"), std::string::npos);
  asio::io_context io;
  EXPECT_THROW(AcquisitionComponent(io, AcquisitionConfig{}, {}), std::invalid_argument);
}

TEST(AcquisitionComponent, PairsUdpDatagramsAndDiscardsFramesNamingTheWrongCamera) {
  RSMS_VERIFIES("LLR-ACQ-018", "LLR-ACQ-019", "LLR-ACQ-016");
  asio::io_context io;
  const auto base = static_cast<unsigned short>(41000 + (getpid() % 4000) * 2);
  AcquisitionConfig c;
  c.link = CameraLinkKind::kUdp;
  c.udp[0].port = base;
  c.udp[1].port = static_cast<unsigned short>(base + 1);
  c.assembler.timeout = 30ms;
  asio::ip::udp::socket tx(io, asio::ip::udp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  std::vector<rsms::StereoCentroids> out;
  auto send_frame = [&](const Trigger& t, int cam, std::uint8_t id, bool corrupt) {
    CameraFrame f;
    f.camera_id = id;
    f.frame_counter = static_cast<std::uint32_t>(t.seq_no);
    f.trigger_index = static_cast<std::uint8_t>(t.k);
    f.flags = t.seq_no % 4 == 1 ? rsms::acquisition::kFlagOverexposed : std::uint8_t{0};  // passed through
    f.blob_count = 2;
    f.blobs[0] = {100.5F + static_cast<float>(cam), 200.25F, 150.0F};
    f.blobs[1] = {300.0F, 400.0F, 90.0F};
    std::byte buf[rsms::acquisition::kMaxFrameBytes];
    const std::size_t n = encode_frame(f, buf);
    if (corrupt) buf[12] ^= std::byte{0x10};
    tx.send_to(asio::buffer(buf, n),
               asio::ip::udp::endpoint(asio::ip::make_address("127.0.0.1"), cam == 0 ? base : base + 1));
  };
  AcquisitionComponent acq(
      io, c, [&](const rsms::StereoCentroids& s) { out.push_back(s); },
      [&](const Trigger& t) {
        send_frame(t, 0, 0, t.seq_no == 5);              // seq 5: a damaged left datagram
        send_frame(t, 1, t.seq_no == 9 ? 0 : 1, false);  // seq 9: right link, left camera id
      });
  const auto t0 = AcquisitionComponent::now();
  rsms::simulation::RotorPulseSource pulses(io, rsms::simulation::RotorSpeedProfile(2930.0), t0,
                                            [&](std::chrono::nanoseconds t) { acq.on_pulse(t); });
  acq.start();
  ASSERT_TRUE(run_until(io, [&] { return acq.counters().camera[1].link_state == rsms::platform::LinkState::kOpen; }));
  pulses.start();
  ASSERT_TRUE(run_until(io, [&] { return out.size() >= 30; }));
  pulses.stop();
  acq.stop_triggers();
  ASSERT_TRUE(run_until(io, [&] { return out.size() >= acq.counters().triggers; }));
  bool done = false;
  acq.stop([&] { done = true; });
  ASSERT_TRUE(run_until(io, [&] { return done; }));
  const auto k = acq.counters();
  EXPECT_EQ(k.samples, k.triggers);
  EXPECT_EQ(k.camera[0].decoder.bad_crc, 1U);
  EXPECT_EQ(k.camera[1].wrong_camera_id, 1U);
  EXPECT_EQ(k.missing, 2U);
  for (const auto& s : out) {
    const bool expect_complete = s.seq_no() != 5 && s.seq_no() != 9;
    EXPECT_EQ(s.complete(), expect_complete) << s.seq_no();
    if (!expect_complete) continue;
    ASSERT_EQ(s.left().blobs().size(), 2U);
    EXPECT_EQ(s.left().blobs()[0].x_px(), 100.5F);
    EXPECT_EQ(s.right().blobs()[0].x_px(), 101.5F);
    EXPECT_EQ(s.left().frame_counter(), s.seq_no());
    const std::uint8_t flags = s.seq_no() % 4 == 1 ? rsms::acquisition::kFlagOverexposed : std::uint8_t{0};
    EXPECT_EQ(s.left().frame_flags(), flags) << s.seq_no();
    EXPECT_EQ(s.right().frame_flags(), flags) << s.seq_no();
    EXPECT_GE(s.frame_bytes_time_ns(), s.trigger_time_ns());
    EXPECT_EQ(s.triggers_per_rev(), 7);
    EXPECT_NEAR(s.azimuth_deg(), 360.0 / 7 * s.k(), 1e-9);
  }
  const auto it5 = std::find_if(out.begin(), out.end(), [](const auto& s) { return s.seq_no() == 5; });
  ASSERT_NE(it5, out.end());
  EXPECT_EQ(it5->reason().to_string(), "left: no frame within the timeout");
  io.restart();
  io.run_for(20ms);
}

// An external trigger source: its triggers are opened and paired like generated ones; one that does not follow
// the previous (repeated (revolution, k), seq gap, k >= N) is refused and counted; pulses are ignored.
TEST(AcquisitionComponent, TakesTriggersFromAnExternalSourceAndRefusesOnesThatDoNotFollow) {
  RSMS_VERIFIES("LLR-ACQ-018", "LLR-ACQ-019");
  asio::io_context io;
  const auto base = static_cast<unsigned short>(45000 + (getpid() % 4000) * 2);
  AcquisitionConfig c;
  c.link = CameraLinkKind::kUdp;
  c.udp[0].port = base;
  c.udp[1].port = static_cast<unsigned short>(base + 1);
  c.trigger_source = rsms::acquisition::TriggerSource::kExternal;
  c.assembler.timeout = 30ms;
  asio::ip::udp::socket tx(io, asio::ip::udp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  std::vector<rsms::StereoCentroids> out;
  AcquisitionComponent acq(
      io, c, [&](const rsms::StereoCentroids& s) { out.push_back(s); },
      [&](const Trigger& t) {
        for (int cam = 0; cam < 2; ++cam) {
          CameraFrame f;
          f.camera_id = static_cast<std::uint8_t>(cam);
          f.frame_counter = static_cast<std::uint32_t>(t.seq_no);
          f.trigger_index = static_cast<std::uint8_t>(t.k);
          f.blob_count = 1;
          f.blobs[0] = {100.0F, 200.0F, 50.0F};
          std::byte buf[rsms::acquisition::kMaxFrameBytes];
          const std::size_t n = encode_frame(f, buf);
          tx.send_to(asio::buffer(buf, n),
                     asio::ip::udp::endpoint(asio::ip::make_address("127.0.0.1"), cam == 0 ? base : base + 1));
        }
      });
  acq.start();
  ASSERT_TRUE(run_until(io, [&] { return acq.counters().camera[1].link_state == rsms::platform::LinkState::kOpen; }));
  const auto t0 = AcquisitionComponent::now();
  auto trig = [&](std::uint64_t seq, std::uint32_t rev, std::uint16_t k) {
    Trigger t;
    t.seq_no = seq;
    t.revolution = rev;
    t.k = k;
    t.time = t0 + std::chrono::microseconds(100) * static_cast<std::int64_t>(seq);
    t.azimuth_deg = 360.0 / 7 * k;
    return t;
  };
  acq.on_pulse(t0);  // ignored: the source is external
  for (std::uint64_t i = 0; i < 10; ++i) acq.on_external_trigger(trig(i, static_cast<std::uint32_t>(i / 7), i % 7));
  acq.on_external_trigger(trig(10, 1, 2));  // (1, 2) again
  acq.on_external_trigger(trig(12, 1, 3));  // seq gap
  acq.on_external_trigger(trig(10, 1, 7));  // k >= N
  acq.on_external_trigger(trig(10, 1, 3));  // follows: accepted
  ASSERT_TRUE(run_until(io, [&] { return out.size() >= 11; }));
  acq.stop_triggers();
  bool done = false;
  acq.stop([&] { done = true; });
  ASSERT_TRUE(run_until(io, [&] { return done; }));
  const auto k = acq.counters();
  EXPECT_EQ(k.triggers, 11U);
  EXPECT_EQ(k.external_triggers_rejected, 3U);
  EXPECT_EQ(k.pulses_ignored, 1U);
  EXPECT_EQ(k.trigger_generator.triggers, 0U);
  EXPECT_EQ(k.paired, 11U);
  ASSERT_EQ(out.size(), 11U);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].seq_no(), i);
    EXPECT_EQ(out[i].k(), i % 7);
    EXPECT_TRUE(out[i].complete());
  }
  io.restart();
  io.run_for(20ms);
}

}  // namespace
