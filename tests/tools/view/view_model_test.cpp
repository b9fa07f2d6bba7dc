// The live view's model (tools/view/view_model.hpp): what the page is sent for each input, with the time given
// by hand; no DDS, no sockets.
#include "tools/view/view_model.hpp"

#include <gtest/gtest.h>

#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using rsms::dds::BusEvent;
using rsms::view::BusState;
using rsms::view::ViewModel;

namespace {

namespace ss = rsms::sample_status;

rsms::BladeState state(std::uint16_t blade, std::int64_t t_ms, ss::SampleStatus status, double flap = 4.0) {
  rsms::BladeState s;
  s.blade_id(blade);
  s.revolution(static_cast<std::uint32_t>(t_ms / 200));
  s.trigger_time_ns(t_ms * 1'000'000);
  s.azimuth_deg(51.43);
  s.flap_deg(flap);
  s.status(status);
  return s;
}

BusEvent event(BusEvent::Kind kind, int count = 1) { return BusEvent{kind, "rsms/BladeState", "w", count}; }

constexpr std::int64_t kWall = 1'766'000'000'000'000'000;  // a UTC time, ns

}  // namespace

TEST(ViewModel, TheBannerSaysWhatThePaiSaysAndClearsWhenDataFlow) {
  RSMS_VERIFIES("LLR-VIEW-004");
  ViewModel model;
  auto bus = [&](std::chrono::nanoseconds since) { return model.take_update(since, kWall).at("bus"); };
  EXPECT_EQ(bus(1s).at("state"), "waiting");
  EXPECT_EQ(bus(1s).at("banner"), "");
  const auto none = bus(3s);
  EXPECT_EQ(none.at("state"), "no_publisher");
  EXPECT_EQ(none.at("banner"), "NO PUBLISHER: no BladeState writer on this domain yet (is `rsms run` running?)");
  model.on_bus_event(event(BusEvent::Kind::kWriterMatched, 1));
  EXPECT_EQ(bus(4s).at("state"), "live");
  model.on_blade_state(state(0, 0, ss::VALID));
  model.on_bus_event(event(BusEvent::Kind::kDeadlineMissed));
  const auto stopped = bus(5s);
  EXPECT_EQ(stopped.at("state"), "data_stopped");
  EXPECT_EQ(stopped.at("banner"), "DATA STOPPED: no BladeState within the deadline (2 trigger periods)");
  EXPECT_EQ(stopped.at("deadline_misses"), 1);
  model.on_blade_state(state(0, 30, ss::VALID));  // data resume
  EXPECT_EQ(bus(6s).at("banner"), "");
  model.on_bus_event(event(BusEvent::Kind::kLivelinessLost));
  EXPECT_EQ(bus(7s).at("state"), "publisher_lost");
  model.on_bus_event(event(BusEvent::Kind::kLivelinessRecovered));
  EXPECT_EQ(bus(7s).at("state"), "live");
  model.on_bus_event(event(BusEvent::Kind::kWriterUnmatched, 0));
  const auto gone = bus(8s);
  EXPECT_EQ(gone.at("state"), "publisher_gone");
  EXPECT_EQ(gone.at("banner"), "PUBLISHER GONE: BladeState publisher gone (0 left)");
  EXPECT_EQ(model.bus_state(), BusState::kPublisherGone);
  // Events of other topics do not move the banner.
  model.on_bus_event(BusEvent{BusEvent::Kind::kWriterMatched, "rsms/HealthStatus", "w", 1});
  EXPECT_EQ(bus(9s).at("state"), "publisher_gone");
}

TEST(ViewModel, HealthShowsLevelReasonAndTheTimeItChanged) {
  RSMS_VERIFIES("LLR-VIEW-005");
  ViewModel model;
  rsms::HealthStatus h;
  h.component_name("acquisition");
  h.unit_name("camera-L");
  h.state(rsms::health_state::OK);
  model.on_health(h, kWall);
  model.on_health(h, kWall + 1'000'000'000);  // the same again: not a change
  auto health = model.take_update(1s, kWall + 1'000'000'000).at("health");
  ASSERT_EQ(health.size(), 1u);
  EXPECT_EQ(health[0].at("component"), "acquisition");
  EXPECT_EQ(health[0].at("unit"), "camera-L");
  EXPECT_EQ(health[0].at("level"), "OK");
  EXPECT_EQ(health[0].at("changed_wall_ns"), kWall);
  EXPECT_EQ(health[0].at("received_wall_ns"), kWall + 1'000'000'000);
  h.state(rsms::health_state::FAILED);
  h.reason("camera stalled: no frame for 2 trigger periods");
  model.on_health(h, kWall + 2'000'000'000);
  health = model.snapshot(kWall + 2'000'000'000).at("health");
  EXPECT_EQ(health[0].at("level"), "FAILED");
  EXPECT_EQ(health[0].at("reason"), "camera stalled: no frame for 2 trigger periods");
  EXPECT_EQ(health[0].at("changed_wall_ns"), kWall + 2'000'000'000);
}

TEST(ViewModel, TheSessionPanelHasIdentityRpmTriggerRateAndCountsByStatus) {
  RSMS_VERIFIES("LLR-VIEW-006");
  ViewModel model;
  rsms::SessionConfiguration session;
  session.session_name("rsms-run");
  session.software_version("0.1.0");
  session.source_revision("abc1234");
  session.triggers_per_rev(7);
  session.nominal_rpm(293.0);
  session.calibration_yaml("calibration text");
  session.target_yaml("pattern: C\n");
  model.on_session(session);
  // Blade 0 at 35 Hz (every 28.57 ms... here 28 ms), three statuses; blade 1 one sample.
  for (int i = 0; i < 10; ++i)
    model.on_blade_state(state(0, i * 28, i == 3 ? ss::MISSING : (i == 5 ? ss::RECOVERED : ss::VALID)));
  model.on_blade_state(state(1, 5, ss::DEGRADED), kWall);  // received at kWall: the page's delay is from there
  rsms::RotorHarmonics h;
  h.blade_id(0);
  h.revolution(7);
  h.rpm(292.5);
  h.determined(false);  // too few samples: coefficients must not be shown
  h.flap().mean_deg(123.0);
  model.on_harmonics(h);
  const auto u = model.take_update(1s, kWall);
  const auto& s = u.at("session");
  EXPECT_EQ(s.at("name"), "rsms-run");
  EXPECT_EQ(s.at("source_revision"), "abc1234");
  EXPECT_EQ(s.at("triggers_per_rev"), 7);
  EXPECT_EQ(s.at("nominal_rpm"), 293.0);
  EXPECT_EQ(s.at("calibration").at("bytes"), 16);
  EXPECT_EQ(s.at("calibration").at("digest").get<std::string>().size(), 16u);
  EXPECT_NE(s.at("calibration").at("digest"), s.at("target").at("digest"));
  const auto& counts = u.at("counts");
  EXPECT_EQ(counts.at("total"), 11);
  EXPECT_EQ(counts.at("VALID"), 8);
  EXPECT_EQ(counts.at("MISSING"), 1);
  EXPECT_EQ(counts.at("RECOVERED"), 1);
  EXPECT_EQ(counts.at("DEGRADED"), 1);
  const auto& b0 = u.at("blades")[0];
  EXPECT_EQ(b0.at("blade"), 0);
  EXPECT_EQ(b0.at("rpm"), 292.5);
  EXPECT_NEAR(b0.at("trigger_rate_hz").get<double>(), 1000.0 / 28.0, 1e-9);
  EXPECT_EQ(b0.at("counts").at("total"), 10);
  EXPECT_TRUE(u.at("blades")[1].at("trigger_rate_hz").is_null());  // one sample: no rate yet
  // The undetermined revolution's harmonics are null, never numbers.
  ASSERT_EQ(u.at("harmonics").size(), 1u);
  EXPECT_TRUE(u.at("harmonics")[0].at("flap").at("mean").is_null());
  EXPECT_TRUE(u.at("harmonics")[0].at("tpp_long").is_null());
  // The points: blade 0's ten samples pass through (sparse), the MISSING one as a gap (null), with statuses.
  const auto& points = u.at("points");
  ASSERT_EQ(points.size(), 11u);
  EXPECT_EQ(points[3].at("status"), "MISSING");
  EXPECT_TRUE(points[3].at("flap").is_null());
  EXPECT_EQ(points[5].at("status"), "RECOVERED");
  EXPECT_EQ(points[5].at("flap"), 4.0);
  EXPECT_EQ(points[10].at("blade"), 1);
  EXPECT_DOUBLE_EQ(points[10].at("rx_ms").get<double>(), static_cast<double>(kWall) * 1e-6);
  // Taken once: the next update has no points and no harmonics, the panels remain.
  const auto next = model.take_update(2s, kWall);
  EXPECT_TRUE(next.at("points").empty());
  EXPECT_TRUE(next.at("harmonics").empty());
  EXPECT_EQ(next.at("counts").at("total"), 11);
  EXPECT_GT(next.at("seq").get<int>(), u.at("seq").get<int>());
}
