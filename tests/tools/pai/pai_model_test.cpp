// The PAI display model: what the pilot-side stand-in says for each input, deterministic, no DDS.
#include <gtest/gtest.h>

#include "tests/support/requirement_tag.hpp"
#include "tools/pai/pai_model.hpp"

using namespace std::chrono_literals;
using rsms::dds::BusEvent;
using rsms::pai::PaiModel;

namespace {

rsms::BladeState state(std::uint32_t revolution, rsms::sample_status::SampleStatus status) {
  rsms::BladeState s;
  s.blade_id(0);
  s.revolution(revolution);
  s.status(status);
  return s;
}

rsms::RotorHarmonics harmonics(std::uint32_t revolution) {
  rsms::RotorHarmonics h;
  h.blade_id(0);
  h.revolution(revolution);
  h.rpm(293.0);
  h.samples_expected(7);
  h.samples_used(6);
  h.determined(true);
  h.samples_missing(true);
  h.flap().mean_deg(4.25);
  h.flap().cos_deg({-1.5, 0.1});
  h.flap().sin_deg({0.75, 0.0});
  h.tpp_longitudinal_tilt_deg(-1.5);
  h.tpp_lateral_tilt_deg(0.75);
  return h;
}

bool contains(const PaiModel::Lines& lines, const std::string& text) {
  for (const auto& l : lines) {
    if (l.find(text) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST(PaiModel, RevolutionLineShowsFlapHarmonicsTiltQualityAndHealth) {
  RSMS_VERIFIES("LLR-PAI-001");
  PaiModel model;
  for (int k = 0; k < 6; ++k) model.on_blade_state(state(12, rsms::sample_status::VALID));
  model.on_blade_state(state(12, rsms::sample_status::MISSING));
  rsms::HealthStatus health;
  health.component_name("acquisition");
  health.unit_name("camera-L");
  health.state(rsms::health_state::DEGRADED);
  health.reason("missing-frame rate 2 %");
  EXPECT_TRUE(contains(model.on_health(health), "health acquisition/camera-L: DEGRADED (missing-frame rate 2 %)"));
  const auto lines = model.on_harmonics(harmonics(12));
  ASSERT_EQ(lines.size(), 1u);
  const std::string& line = lines[0];
  EXPECT_NE(line.find("rev     12"), std::string::npos) << line;
  EXPECT_NE(line.find("flap mean   4.250"), std::string::npos) << line;
  EXPECT_NE(line.find("b1c  -1.500"), std::string::npos) << line;
  EXPECT_NE(line.find("b1s   0.750"), std::string::npos) << line;
  EXPECT_NE(line.find("TPP tilt long  -1.500 lat   0.750"), std::string::npos) << line;
  EXPECT_NE(line.find("samples 6/7 (V6 R0 D0 I0 M1) [samples missing]"), std::string::npos) << line;
  EXPECT_NE(line.find("health DEGRADED acquisition/camera-L"), std::string::npos) << line;
  EXPECT_EQ(model.summary().revolutions_seen, 1u);
  EXPECT_EQ(model.summary().samples_seen, 7u);
  EXPECT_EQ(model.summary().samples.missing, 1u);
}

TEST(PaiModel, UndeterminedRevolutionWithholdsTheHarmonics) {
  RSMS_VERIFIES("LLR-PAI-001");
  PaiModel model;
  auto h = harmonics(3);
  h.determined(false);
  h.samples_used(2);
  const auto lines = model.on_harmonics(h);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("NOT DETERMINED: 2 of 7 samples usable"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("b1c"), std::string::npos) << lines[0];
}

TEST(PaiModel, SaysWhenNoPublisherIsThereOnce) {
  RSMS_VERIFIES("LLR-PAI-002");
  PaiModel model(3s);
  EXPECT_TRUE(model.on_tick(1s).empty());
  EXPECT_TRUE(contains(model.on_tick(3s), "NO PUBLISHER"));
  EXPECT_TRUE(model.on_tick(10s).empty());  // said once, not every tick
}

TEST(PaiModel, NoPublisherWarningIsNotGivenWhenAWriterMatched) {
  RSMS_VERIFIES("LLR-PAI-002");
  PaiModel model(3s);
  EXPECT_TRUE(contains(model.on_bus_event({BusEvent::Kind::kWriterMatched, "rsms/BladeState", "w", 1}),
                       "BladeState publisher found"));
  EXPECT_TRUE(model.on_tick(5s).empty());
}

TEST(PaiModel, DataStopIsSaidOnceAndResumptionReportsTheRepeats) {
  RSMS_VERIFIES("LLR-PAI-003");
  PaiModel model;
  const BusEvent miss{BusEvent::Kind::kDeadlineMissed, "rsms/BladeState", "i", 1};
  EXPECT_TRUE(contains(model.on_bus_event(miss), "DATA STOPPED"));
  EXPECT_TRUE(model.on_bus_event(miss).empty());
  EXPECT_TRUE(model.on_bus_event(miss).empty());
  EXPECT_TRUE(contains(model.on_blade_state(state(1, rsms::sample_status::VALID)),
                       "data resumed (2 deadline misses while stopped)"));
  EXPECT_EQ(model.summary().deadline_misses, 3u);
  // Events of other topics do not speak for BladeState.
  EXPECT_TRUE(model.on_bus_event({BusEvent::Kind::kDeadlineMissed, "rsms/HealthStatus", "i", 1}).empty());
}

TEST(PaiModel, LostPublisherIsSaid) {
  RSMS_VERIFIES("LLR-PAI-003");
  PaiModel model;
  EXPECT_TRUE(contains(model.on_bus_event({BusEvent::Kind::kLivelinessLost, "rsms/BladeState", "w", 1}),
                       "liveliness lease expired"));
  EXPECT_EQ(model.summary().publishers_lost, 1u);
}
