// `rsms acquisition --simulate` as a real process: simulated cameras on ptys plus the acquisition for 20 s,
// its JSON summary checked against the accounting rules of issue 5.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

// The first integer value of "key" at or after `from` in `json` (-1 if absent).
long long value_of(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::size_t at = json.find("\"" + key + "\": ", from);
  if (at == std::string::npos) return -1;
  return std::stoll(json.substr(at + key.size() + 4));
}

TEST(AcquisitionProcess, SimulatedRunOf20SecondsAccountsForEveryTriggerInItsJsonSummary) {
  RSMS_VERIFIES("LLR-ACQ-024", "LLR-ACQ-019", "LLR-ACQ-020", "LLR-SIM-022");
  const std::string summary = "/tmp/rsms-acquisition-summary-" + std::to_string(getpid()) + ".json";
  const auto r =
      rsms::test::run_process(RSMS_CLI_PATH, {"acquisition", "--simulate", "--duration", "20", "--byte-error-rate",
                                              "1e-3", "--drop-rate", "0.01", "--summary-json", summary});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("t =   10 s: triggers"), std::string::npos) << r.output;  // a progress line
  EXPECT_NE(r.output.find("PASSED"), std::string::npos) << r.output;
  std::ifstream in(summary);
  ASSERT_TRUE(in) << summary;
  std::stringstream text;
  text << in.rdbuf();
  const std::string json = text.str();
  std::remove(summary.c_str());

  const long long triggers = value_of(json, "triggers");
  // 20 s at 293 rpm and 7 per revolution: 683 triggers, less the two revolutions of acquiring.
  EXPECT_GT(triggers, 600);
  EXPECT_LT(triggers, 700);
  EXPECT_EQ(value_of(json, "paired") + value_of(json, "missing"), triggers);
  EXPECT_EQ(value_of(json, "samples"), triggers);
  for (const std::string cam : {"left", "right"}) {
    SCOPED_TRACE(cam);
    const std::size_t at = json.find("\"" + cam + "\": {");
    ASSERT_NE(at, std::string::npos);
    const long long accepted = value_of(json, "accepted", at), lost = value_of(json, "lost", at);
    EXPECT_EQ(accepted + lost, triggers);
    EXPECT_EQ(value_of(json, "rejected", at) + value_of(json, "never_arrived", at), lost);
    EXPECT_EQ(value_of(json, "corrupted_accepted", at), 0);
    EXPECT_GT(value_of(json, "bad_crc", at), 0);  // errors were injected and rejected
    EXPECT_GT(value_of(json, "dropped", at), 0);
  }
  EXPECT_NE(json.find("\"no_corrupted_frame_accepted\": true"), std::string::npos);
  EXPECT_NE(json.find("\"passed\": true"), std::string::npos);
  EXPECT_NE(json.find("\"peak_end\": "), std::string::npos);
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
