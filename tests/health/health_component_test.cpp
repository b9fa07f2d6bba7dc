// The health component on its strand: records handed to it are judged once per window, one HealthStatus per
// component per window, published on DDS; bad options are refused before anything runs.
#include "health/health_component.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <stdexcept>
#include <vector>

#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;

namespace {

rsms::dds::ParticipantOptions unique_bus() {
  rsms::dds::ParticipantOptions o;
  o.domain_id = 60 + static_cast<int>((getpid() + 113) % 150);
  o.partition = "rsms-health-component-" + std::to_string(getpid());
  o.name = "health-component-test";
  return o;
}

rsms::StereoCentroids record(bool complete) {
  rsms::StereoCentroids s;
  s.complete(complete);
  return s;
}

rsms::BladeState state(rsms::sample_status::SampleStatus status) {
  rsms::BladeState s;
  s.status(status);
  return s;
}

}  // namespace

TEST(HealthComponent, JudgesEachComponentPerWindowFromTheRecordsHandedToIt) {
  RSMS_VERIFIES("LLR-HLT-002", "HLR-FLT-001");
  rsms::platform::Runtime runtime(1);
  rsms::dds::DdsParticipant participant(unique_bus());
  std::vector<rsms::HealthStatus> published;  // the components' own (unit "") acquisition and estimation status
  std::uint64_t all = 0;
  rsms::health::HealthComponentOptions options;
  options.window = 200ms;
  rsms::health::HealthComponent health(runtime.make_strand(), participant, options, [&](const rsms::HealthStatus& h) {
    ++all;
    if (!std::string(h.unit_name()).empty() || h.component_name() == "health") return;
    published.push_back(h);
    if (published.size() == 4) health.stop([&] { runtime.stop(); });
  });
  health.start();
  // First window: 19 paired records and 1 MISSING (5 %: DEGRADED); 20 samples, all usable (OK).
  for (int i = 0; i < 20; ++i) {
    health.post(record(i != 7));
    health.post(state(i == 3 ? rsms::sample_status::RECOVERED : rsms::sample_status::VALID));
  }
  // Second window: nothing arrives (STALE).
  EXPECT_EQ(runtime.run(5s), rsms::platform::Runtime::Ended::kStopped);
  ASSERT_EQ(published.size(), 4u);
  EXPECT_EQ(published[0].component_name(), "acquisition");
  EXPECT_EQ(published[0].state(), rsms::health_state::DEGRADED) << published[0].reason();
  EXPECT_NE(std::string(published[0].reason()).find("5.0 % of 20 samples lost (1 missing, 0 invalid)"),
            std::string::npos)
      << published[0].reason();
  EXPECT_EQ(published[0].triggers(), 20u);
  EXPECT_EQ(published[0].missing(), 1u);
  EXPECT_EQ(published[1].component_name(), "estimation");
  EXPECT_EQ(published[1].state(), rsms::health_state::OK) << published[1].reason();
  EXPECT_EQ(published[1].valid(), 19u);
  EXPECT_EQ(published[1].recovered(), 1u);
  EXPECT_EQ(published[2].state(), rsms::health_state::STALE);
  EXPECT_EQ(published[3].state(), rsms::health_state::STALE);
  EXPECT_EQ(published[3].triggers(), 20u);  // cumulative counts carry on
  EXPECT_LT(published[0].seq_no(), published[3].seq_no());
  // Every window also publishes the health loop's own status and the units camera-L, camera-R and trigger.
  EXPECT_EQ(health.published(), all);
  EXPECT_GE(all, 2u * 6u);
  EXPECT_EQ(health.windows(), 2u);
}

TEST(HealthComponent, RefusesAnEmptyWindowAndCrossedThresholds) {
  RSMS_VERIFIES("LLR-HLT-002");
  rsms::platform::Runtime runtime(1);
  rsms::dds::DdsParticipant participant(unique_bus());
  rsms::health::HealthComponentOptions zero;
  zero.window = 0ms;
  EXPECT_THROW(rsms::health::HealthComponent(runtime.make_strand(), participant, zero), std::invalid_argument);
  rsms::health::HealthComponentOptions crossed;
  crossed.thresholds.degraded_loss_fraction = 0.6;
  EXPECT_THROW(rsms::health::HealthComponent(runtime.make_strand(), participant, crossed), std::invalid_argument);
}
