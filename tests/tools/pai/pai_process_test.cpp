// `rsms pai` as a separate process against a publisher on a real DDS bus (this test, on its own domain).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_writer.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/RotorHarmonicsPubSubTypes.h"
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

using namespace std::chrono_literals;

TEST(PaiProcess, ShowsEveryRevolutionAndSaysWhenDataStop) {
  RSMS_VERIFIES("LLR-PAI-001", "LLR-PAI-003", "LLR-PAI-004");
  const int domain = 60 + static_cast<int>(getpid() % 150);
  const std::string summary = "/tmp/rsms-pai-summary-" + std::to_string(getpid()) + ".json";
  rsms::test::ChildProcess pai(
      RSMS_CLI_PATH, {"pai", "--domain", std::to_string(domain), "--duration", "6", "--json", summary});

  rsms::dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "test-estimation";
  rsms::dds::DdsParticipant participant(options);
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> states(participant, rsms::dds::kBladeStateTopic, 10);
  rsms::dds::TypedWriter<rsms::RotorHarmonicsPubSubType> harmonics(participant, rsms::dds::kRotorHarmonicsTopic);
  // Both sides of discovery: our writers see the PAI's readers, and the PAI says it found the publisher.
  for (int i = 0; i < 300 && (states.matched_readers() == 0 || harmonics.matched_readers() == 0 ||
                              pai.output_so_far().find("BladeState publisher found") == std::string::npos);
       ++i) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(states.matched_readers(), 0) << "rsms pai never subscribed";
  // Five revolutions of 7 samples at about the real rate, each closed by its harmonics.
  std::uint64_t seq = 0;
  for (std::uint32_t rev = 0; rev < 5; ++rev) {
    for (std::uint16_t k = 0; k < 7; ++k) {
      rsms::BladeState s;
      s.blade_id(0);
      s.seq_no(seq++);
      s.revolution(rev);
      s.k(k);
      s.status(k == 3 && rev == 2 ? rsms::sample_status::RECOVERED : rsms::sample_status::VALID);
      states.write(s);
      std::this_thread::sleep_for(28ms);
    }
    rsms::RotorHarmonics h;
    h.blade_id(0);
    h.revolution(rev);
    h.rpm(293.0);
    h.samples_expected(7);
    h.samples_used(7);
    h.determined(true);
    h.flap().mean_deg(4.0 + rev);
    h.flap().cos_deg({-1.0});
    h.flap().sin_deg({0.5});
    harmonics.write(h);
  }
  // Then silence: the PAI must say the data stopped.
  const auto result = pai.wait(20);
  EXPECT_EQ(result.exit_code, 0) << result.output;
  for (int rev = 0; rev < 5; ++rev) {
    EXPECT_NE(result.output.find("rev      " + std::to_string(rev) + " blade 0"), std::string::npos) << result.output;
  }
  EXPECT_NE(result.output.find("flap mean   8.000"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("(V6 R1 D0 I0 M0)"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("DATA STOPPED"), std::string::npos) << result.output;

  const nlohmann::json json = rsms::test::read_json_file(summary);
  EXPECT_EQ(json.at("revolutions_seen").get<long long>(), 5) << json;
  EXPECT_EQ(json.at("samples_seen").get<long long>(), 35) << json;
  std::remove(summary.c_str());
}

TEST(PaiProcess, SaysPlainlyWhenNoPublisherIsThere) {
  RSMS_VERIFIES("LLR-PAI-002", "LLR-PAI-004");
  const int domain = 60 + static_cast<int>((getpid() + 71) % 150);
  const auto result = rsms::test::run_process(RSMS_CLI_PATH, {"pai", "--domain", std::to_string(domain), "--partition",
                                                              "nobody-" + std::to_string(getpid()), "--duration", "4"});
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("NO PUBLISHER"), std::string::npos) << result.output;
}
