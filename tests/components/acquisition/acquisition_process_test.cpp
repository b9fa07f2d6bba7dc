// `rsms acquisition --simulate` as a real process: simulated cameras on ptys plus the acquisition for 20 s,
// its JSON summary checked against the accounting rules of issue 5.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

TEST(AcquisitionProcess, SimulatedRunOf20SecondsAccountsForEveryTriggerInItsJsonSummary) {
  RSMS_VERIFIES("LLR-ACQ-024", "LLR-ACQ-019", "LLR-ACQ-020", "LLR-SIM-022");
  const std::string summary = "/tmp/rsms-acquisition-summary-" + std::to_string(getpid()) + ".json";
  const auto r =
      rsms::test::run_process(RSMS_CLI_PATH, {"acquisition", "--simulate", "--duration", "20", "--byte-error-rate",
                                              "1e-3", "--drop-rate", "0.01", "--json", summary});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("t =   10 s: triggers"), std::string::npos) << r.output;  // a progress line
  EXPECT_NE(r.output.find("PASSED"), std::string::npos) << r.output;
  const nlohmann::json j = rsms::test::read_json_file(summary);
  std::remove(summary.c_str());
  ASSERT_TRUE(j.is_object()) << summary;

  const auto triggers = j.at("triggers").get<long long>();
  // 20 s at 293 rpm and 7 per revolution: 683 triggers, less the two revolutions of acquiring.
  EXPECT_GT(triggers, 600);
  EXPECT_LT(triggers, 700);
  EXPECT_EQ(j.at("paired").get<long long>() + j.at("missing").get<long long>(), triggers);
  EXPECT_EQ(j.at("samples").get<long long>(), triggers);
  for (const std::string cam : {"left", "right"}) {
    SCOPED_TRACE(cam);
    const nlohmann::json& c = j.at("cameras").at(cam);
    const auto accepted = c.at("accepted").get<long long>(), lost = c.at("lost").get<long long>();
    EXPECT_EQ(accepted + lost, triggers);
    EXPECT_EQ(c.at("rejected").get<long long>() + c.at("never_arrived").get<long long>(), lost);
    EXPECT_EQ(c.at("corrupted_accepted").get<long long>(), 0);
    EXPECT_GT(c.at("link_rejections").at("bad_crc").get<long long>(), 0);  // errors were injected and rejected
    EXPECT_GT(c.at("camera_sent").at("dropped").get<long long>(), 0);
  }
  EXPECT_TRUE(j.at("checks").at("no_corrupted_frame_accepted").get<bool>());
  EXPECT_TRUE(j.at("passed").get<bool>());
  EXPECT_GT(j.at("memory_kb").at("peak_end").get<long long>(), 0);
}

TEST(AcquisitionProcess, RefusesToRunWithoutSimulateOrWithABadRate) {
  RSMS_VERIFIES("LLR-CLI-002");
  RSMS_VERIFIES_INTERFACE_ONLY("LLR-ACQ-024");
  auto r = rsms::test::run_process(RSMS_CLI_PATH, {"acquisition"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--simulate is required"), std::string::npos) << r.output;
  r = rsms::test::run_process(RSMS_CLI_PATH, {"acquisition", "--simulate", "--byte-error-rate", "2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--byte-error-rate must be in [0, 1]"), std::string::npos) << r.output;
}

// The cameras fed from rendered images: the firmware model's frames go through the ptys and every trigger is
// accounted for; an unknown --cameras value is refused naming it.
TEST(AcquisitionProcess, CamerasFedFromRenderedImagesPassTheChecks) {
  RSMS_VERIFIES("LLR-SIM-024", "LLR-ACQ-024");
  auto r =
      rsms::test::run_process(RSMS_CLI_PATH, {"acquisition", "--simulate", "--duration", "4", "--cameras", "images"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cameras see 56 rendered images through the smart-camera firmware model"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("PASSED"), std::string::npos) << r.output;
  r = rsms::test::run_process(RSMS_CLI_PATH, {"acquisition", "--simulate", "--cameras", "photos"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--cameras must be projected or images, not 'photos'"), std::string::npos) << r.output;
}

}  // namespace
