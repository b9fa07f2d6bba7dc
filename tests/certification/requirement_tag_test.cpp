// RSMS_VERIFIES as the trace tool sees it: the IDs land in the gtest XML; a malformed ID fails the test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("rsms-" + name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST(RequirementTag, IdsAppearInGtestXml) {
  RSMS_VERIFIES("LLR-CERT-001");
  const auto dir = fresh_dir("tag-xml");
  const auto xml = dir / "probe.xml";
  const auto r = rsms::test::run_process(RSMS_TAG_PROBE_PATH, {"--gtest_output=xml:" + xml.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = read_file(xml);
  EXPECT_NE(text.find(R"(<property name="requirements" value="HLR-ACC-001 LLR-CERT-001"/>)"), std::string::npos)
      << text;
  std::filesystem::remove_all(dir);
}

TEST(RequirementTag, MalformedIdFailsTheTest) {
  RSMS_VERIFIES("LLR-CERT-001");
  const auto dir = fresh_dir("tag-malformed");
  const auto r = rsms::test::run_process(
      RSMS_TAG_PROBE_PATH,
      {"--gtest_filter=TagProbe.RecordsAnIdGivenAtRunTime", "--gtest_output=xml:" + (dir / "probe.xml").string()},
      {"RSMS_PROBE_ID=HLR-acc-1"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("malformed requirement ID 'HLR-acc-1'"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(RequirementTag, WellFormedIds) {
  RSMS_VERIFIES("LLR-CERT-001");
  EXPECT_TRUE(rsms::test::is_well_formed_requirement_id("HLR-ACC-001"));
  EXPECT_TRUE(rsms::test::is_well_formed_requirement_id("LLR-CERT-012"));
  EXPECT_FALSE(rsms::test::is_well_formed_requirement_id("LLR-EST-01"));
  EXPECT_FALSE(rsms::test::is_well_formed_requirement_id("LLR-est-001"));
  EXPECT_FALSE(rsms::test::is_well_formed_requirement_id("REQ-EST-001"));
  EXPECT_FALSE(rsms::test::is_well_formed_requirement_id("LLR-ESTIMATE-001"));
  EXPECT_FALSE(rsms::test::is_well_formed_requirement_id(" HLR-ACC-001"));
}

// What the trace tool reads (certification/tools/check_requirements.py, read_result_cases): the interface-only IDs
// in their own property beside "requirements", and a GTEST_SKIP as result="skipped", never a pass.
TEST(RequirementTag, InterfaceChecksAndSkipsAppearInGtestXml) {
  RSMS_VERIFIES("LLR-CERT-010", "LLR-CERT-009");
  const auto dir = fresh_dir("tag-interface-skip");
  const auto xml = dir / "probe.xml";
  const auto r = rsms::test::run_process(RSMS_TAG_PROBE_PATH,
                                         {"--gtest_filter=TagProbe.RecordsInterfaceChecksApart:TagProbe.SkipsWhenAsked",
                                          "--gtest_output=xml:" + xml.string()},
                                         {"RSMS_PROBE_SKIP=1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = read_file(xml);
  EXPECT_NE(text.find(R"(<property name="requirements" value="LLR-CERT-001"/>)"), std::string::npos) << text;
  EXPECT_NE(text.find(R"(<property name="interface_only_requirements" value="LLR-CERT-010"/>)"), std::string::npos)
      << text;
  const auto skipped = text.find(R"(name="SkipsWhenAsked")");
  ASSERT_NE(skipped, std::string::npos) << text;
  EXPECT_NE(text.find(R"(result="skipped")", skipped), std::string::npos) << text;
  EXPECT_NE(r.output.find("[  SKIPPED ] TagProbe.SkipsWhenAsked"), std::string::npos)
      << "the line CTest's SKIP_REGULAR_EXPRESSION matches: " << r.output;
  std::filesystem::remove_all(dir);
}
