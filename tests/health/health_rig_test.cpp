// The health component on the virtual rig, as `rsms run` wires it: the real acquisition component reading two
// simulated cameras through pseudo-terminals, its counters read every tick (acquisition_reader), its strand
// pinged, its records handed over. A camera stalled (frames made, not written) is FAILED within two trigger
// periods and OK again when it resumes, and the other camera stays OK; the time to detect is printed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "health/acquisition_reader.hpp"
#include "health/health_component.hpp"
#include "platform/dds/wire_names.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tools/run/simulated_acquisition.hpp"

using namespace std::chrono_literals;

namespace {

std::int64_t now_ns() { return std::chrono::steady_clock::now().time_since_epoch().count(); }

rsms::dds::ParticipantOptions unique_bus() {
  rsms::dds::ParticipantOptions o;
  o.domain_id = 60 + static_cast<int>((getpid() + 97) % 150);
  o.partition = "rsms-health-rig-" + std::to_string(getpid());
  o.name = "health-rig-test";
  return o;
}

}  // namespace

TEST(HealthRig, AStalledCameraOnTheVirtualRigIsFailedWithinTwoTriggerPeriods) {
  RSMS_VERIFIES("LLR-HLT-007", "HLR-FLT-001");
  RSMS_VERIFIES("LLR-HLT-010");
  rsms::platform::Runtime runtime(2);
  rsms::dds::DdsParticipant participant(unique_bus());
  std::mutex mutex;
  struct Seen {
    std::int64_t at;
    std::string unit;
    rsms::health_state::HealthState state;
    std::string reason;
  };
  std::vector<Seen> seen;
  rsms::health::HealthComponentOptions options;
  options.window = 1000ms;
  rsms::health::HealthComponent health(runtime.make_strand(), participant, options, [&](const rsms::HealthStatus& h) {
    const std::lock_guard lock(mutex);
    seen.push_back({now_ns(), h.component_name().to_string() + "/" + h.unit_name().to_string(), h.state(),
                    h.reason().to_string()});
  });
  rsms::tools::SimulatedAcquisitionOptions rig_options;  // 293 rpm, 7 triggers per revolution: 34.2 Hz
  rsms::tools::SimulatedAcquisition rig(runtime.context(), rig_options,
                                        [&](const rsms::StereoCentroids& s) { health.post(s); });
  health.watch_strand("acquisition", rig.acquisition().strand());
  health.watch_acquisition(rsms::health::acquisition_reader(rig.acquisition()));
  rig.start();
  health.start();
  std::int64_t stalled_at = 0, resumed_at = 0;
  boost::asio::steady_timer stall(runtime.context()), resume(runtime.context()), end(runtime.context());
  stall.expires_after(1500ms);
  stall.async_wait([&](const boost::system::error_code&) {
    stalled_at = now_ns();
    rig.camera(0).stall(true);
  });
  resume.expires_after(2500ms);
  resume.async_wait([&](const boost::system::error_code&) {
    resumed_at = now_ns();
    rig.camera(0).stall(false);
  });
  end.expires_after(4000ms);
  end.async_wait([&](const boost::system::error_code&) {
    health.stop();
    rig.finish([&] { runtime.stop(); });
  });
  EXPECT_EQ(runtime.run(20s), rsms::platform::Runtime::Ended::kStopped);

  const std::lock_guard lock(mutex);
  const Seen* failed = nullptr;
  const Seen* frames_back = nullptr;  // the frame watchdog satisfied again
  const Seen* restored = nullptr;     // OK: the missing frames have left the sliding window too
  for (const auto& s : seen) {
    if (s.at < stalled_at) {
      EXPECT_NE(s.state, rsms::health_state::FAILED) << s.unit << " before the stall: " << s.reason;
      continue;
    }
    EXPECT_FALSE(s.unit == "acquisition/camera-R" && s.state == rsms::health_state::FAILED)
        << s.reason << " at " << static_cast<double>(s.at - stalled_at) / 1.0e6 << " ms after the stall";
    if (s.unit != "acquisition/camera-L") continue;
    if (failed == nullptr && s.state == rsms::health_state::FAILED) failed = &s;
    if (frames_back == nullptr && s.at > resumed_at && s.reason.find("no frame for") == std::string::npos) {
      frames_back = &s;
    }
    if (restored == nullptr && s.at > resumed_at && s.state == rsms::health_state::OK) restored = &s;
  }
  ASSERT_NE(failed, nullptr);
  const double detect_ms = static_cast<double>(failed->at - stalled_at) / 1.0e6;
  std::printf("virtual rig, camera L stalled: FAILED %.1f ms after the stall (budget 2 trigger periods, 58 ms): %s\n",
              detect_ms, failed->reason.c_str());
  RecordProperty("camera_stall_detect_ms", std::to_string(detect_ms));
  EXPECT_LE(detect_ms, 58.0);
  ASSERT_NE(frames_back, nullptr);
  ASSERT_NE(restored, nullptr);
  const double back_ms = static_cast<double>(frames_back->at - resumed_at) / 1.0e6;
  const double ok_ms = static_cast<double>(restored->at - resumed_at) / 1.0e6;
  std::printf("virtual rig, camera L resumed: frame watchdog satisfied %.1f ms later (%s: %s), OK %.1f ms later\n",
              back_ms, rsms::dds::to_string(frames_back->state), frames_back->reason.c_str(), ok_ms);
  EXPECT_LE(back_ms, 100.0);
  EXPECT_LE(ok_ms, 1000.0 + 200.0);  // the sliding window (1 s) forgets the missing frames
}
