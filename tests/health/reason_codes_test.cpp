// Event identity by reason code (reason_code.hpp): an event whose numbers or wording change is the same event,
// counted and not published again until its level or codes change; another cause at the same level is a new
// event. Every code is in the docs' table.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "health/event_log.hpp"
#include "health/health_assessor.hpp"
#include "health/reason_code.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using rsms::health::Assessment;
using rsms::health::HealthLevel;
using rsms::health::ReasonCode;
using rsms::health::ReasonCodes;

TEST(ReasonCodes, TheHealthLogIdentifiesAnEventByItsLevelAndCodesNotItsWording) {
  RSMS_VERIFIES("LLR-HLT-013", "HLR-FLT-001");
  rsms::health::EventLog log;
  const Assessment lost{HealthLevel::kDegraded, "5.0 % of 20 samples lost (1 missing, 0 invalid)",
                        ReasonCode::kWindowLoss};
  const Assessment held{HealthLevel::kDegraded,
                        "0.8 % of 120 samples lost (1 missing, 0 invalid); held DEGRADED until 0.50 % or less",
                        ReasonCode::kWindowLoss};
  const Assessment deadline{HealthLevel::kDegraded, "deadline missed on rsms/StereoCentroids (writer unknown)",
                            ReasonCode::kDeadlineMissed};
  EXPECT_EQ(log.record("acquisition", lost).size(), 1u);
  EXPECT_TRUE(log.record("acquisition", held).empty());  // other words, the same code: the same event, counted
  EXPECT_EQ(log.count("acquisition"), 2u);
  const Assessment both = worse_of(lost, deadline);
  EXPECT_EQ(both.codes, ReasonCodes(ReasonCode::kWindowLoss) | ReasonCode::kDeadlineMissed);
  const auto lines = log.record("acquisition", both);  // another code joins: a new event
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "acquisition DEGRADED: " + held.reason + " (x2)");
  EXPECT_EQ(lines[1], "acquisition DEGRADED: " + lost.reason + "; " + deadline.reason);
  // Another cause in the same words is another event.
  const Assessment same_words{HealthLevel::kDegraded, lost.reason + "; " + deadline.reason, ReasonCode::kSamplesLost};
  EXPECT_EQ(log.record("acquisition", same_words).size(), 1u);
  // Without codes (a report heard from another process): by the reason without its numbers.
  EXPECT_EQ(rsms::health::event_key({HealthLevel::kFailed, "no frame for 45 ms"}),
            rsms::health::event_key({HealthLevel::kFailed, "no frame for 90 ms"}));
  EXPECT_FALSE(rsms::health::event_key({HealthLevel::kFailed, "no frame for 45 ms"}) ==
               rsms::health::event_key({HealthLevel::kFailed, "no trigger for 45 ms"}));
}

// The publication on change: a hung strand's ping is published when it passes warn (kPingUnanswered, DEGRADED)
// and when it passes fatal (FAILED), not at every tick while its age grows; answered late it is another event
// (kPingLate), published at once.
TEST(ReasonCodes, AUnitIsPublishedOnChangeOfItsLevelOrCodesNotOfItsNumbers) {
  RSMS_VERIFIES("LLR-HLT-013");
  RSMS_VERIFIES("LLR-HLT-010");
  rsms::health::HealthComponentOptions options;
  options.window = 10s;  // no periodic publication in this test
  rsms::health::HealthAssessor assessor(options);
  const std::size_t acquisition = assessor.watch_ping("acquisition", {20ms, 100ms});
  const std::chrono::nanoseconds t0 = 1000s;
  assessor.start(t0);
  std::vector<Assessment> published;
  std::optional<std::uint64_t> hung_key;
  auto take = [&](const rsms::health::HealthAssessment& a) {
    for (const auto& unit : a.publish) {
      if (unit.unit == rsms::health::Unit::kAcquisition) published.push_back(unit.assessment);
    }
  };
  for (std::chrono::nanoseconds t = t0 + 5ms; t <= t0 + 300ms; t += 5ms) {
    if (hung_key && t == t0 + 200ms) {  // released: the answer, then an assessment (as a bus report would ask)
      assessor.ping_answered(acquisition, *hung_key, t - 1ms);
      take(assessor.assess(t - 1ms));
    }
    for (const auto& [index, key] : assessor.pings_due(t)) {
      if (index == acquisition && t >= t0 + 50ms && !hung_key) {
        hung_key = key;  // this one hangs
      } else {
        assessor.ping_answered(index, key, t);
      }
    }
    take(assessor.tick(t));
  }
  ASSERT_EQ(published.size(), 4u);
  EXPECT_EQ(published[0].level, HealthLevel::kDegraded);
  EXPECT_EQ(published[0].codes, ReasonCodes(ReasonCode::kPingUnanswered));
  EXPECT_EQ(published[1].level, HealthLevel::kFailed);
  EXPECT_EQ(published[1].codes, ReasonCodes(ReasonCode::kPingUnanswered));
  EXPECT_NE(published[1].reason.find("unanswered"), std::string::npos) << published[1].reason;
  EXPECT_EQ(published[2].level, HealthLevel::kFailed);  // answered after 144 ms: the same level, another cause
  EXPECT_EQ(published[2].codes, ReasonCodes(ReasonCode::kPingLate));
  EXPECT_NE(published[2].reason.find("answered after"), std::string::npos) << published[2].reason;
  EXPECT_EQ(published[3].level, HealthLevel::kOk);  // the next ping answered at once
}

// Every reason code is in the docs' table, with its number, name, type and cause.
TEST(ReasonCodes, EveryReasonCodeIsDocumentedWithItsTypeAndCause) {
  RSMS_VERIFIES("LLR-HLT-013");
  std::FILE* f = std::fopen(RSMS_HEALTH_DOCS, "r");
  ASSERT_NE(f, nullptr) << RSMS_HEALTH_DOCS;
  std::string docs;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) docs.append(buffer, n);
  std::fclose(f);
  for (int code = 1; code <= rsms::health::kLastReasonCode; ++code) {
    const std::string name = rsms::health::reason_code_name(static_cast<ReasonCode>(code));
    EXPECT_NE(name, "?") << code;
    EXPECT_NE(docs.find("| " + std::to_string(code) + " | `" + name + "` | "), std::string::npos)
        << "health/docs/README.md: no row for reason code " << code << " " << name;
  }
  EXPECT_EQ(std::string(rsms::health::reason_code_name(static_cast<ReasonCode>(rsms::health::kLastReasonCode + 1))),
            "?");
}
