// check_tag_claims.py (issue 20 item 2, "a tag claims no more than its test asserts") on small trees made here: a
// test naming a requirement of "at most 0.1 deg" that asserts only 0.5 deg fails by the looser-bound rule; the same
// test asserting 0.1 deg passes; a bound the test's file never mentions, without a looser tolerance, is a candidate
// listed for review and does not fail.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;
using rsms::test::write_text_file;

namespace {

// The tag macros as the small tree's test writes them, spelt in pieces so that the requirement checker, reading
// this file, does not take them for tags of this test.
const std::string kVerifies = std::string("RSMS_") + "VERIFIES";
const std::string kInterfaceOnly = kVerifies + "_INTERFACE_ONLY";

class TagClaims : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsms::test::fresh_temp_dir("rsms-tag-claims-");
    write_text_file(root_ / "certification/requirements/hlr.csv",
                    "id,component,parent,verification,text,rationale\n"
                    "HLR-ACC-002,system,,test,\"RSMS should measure with an error of at most 0.1 deg.\",Table 1.\n"
                    "HLR-PUB-001,system,,test,RSMS shall publish within 0.3 ms.,Why.\n");
    write_text_file(root_ / "certification/requirements/llr.csv",
                    "id,component,parent,verification,text,rationale\n"
                    "LLR-EST-061,components/estimation,HLR-ACC-002,test,\"The estimator shall be within 0.1 deg "
                    "on each angle.\",Why.\n");
  }
  void TearDown() override { fs::remove_all(root_); }

  // tags: the lines naming the requirements (kVerifies(...); ...).
  void write_test(const std::string& tags, const std::string& body) {
    write_text_file(root_ / "tests/accuracy_test.cpp", "TEST(Accuracy, Angles) {\n  " + tags + "\n  " + body + "\n}\n");
  }
  rsms::test::ProcessResult run() {
    return rsms::test::run_process(RSMS_PYTHON, {RSMS_TAG_CLAIMS_PATH, "--root", root_.string()});
  }

  fs::path root_;
};

}  // namespace

TEST_F(TagClaims, ATestAssertingALooserAngleBoundThanItsRequirementFailsAndAnUnmentionedBoundIsACandidate) {
  RSMS_VERIFIES("LLR-CERT-015", "HLR-EVD-001");
  const std::string accuracy_tags = kVerifies + "(\"LLR-EST-061\", \"HLR-ACC-002\");";
  write_test(accuracy_tags, "EXPECT_NEAR(lag, truth, 0.5);");
  auto r = run();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("looser bound: tests/accuracy_test.cpp: Accuracy.Angles names LLR-EST-061 (at most 0.1 "
                          "deg) but asserts only 0.5 and never 0.1"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("Accuracy.Angles names HLR-ACC-002 (at most 0.1 deg) but asserts only 0.5"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("tag claims: 2 candidate(s) to review, 2 looser bound(s)"), std::string::npos) << r.output;
  // The same bound asserted (written any way: 0.10 is 0.1): nothing to report.
  write_test(accuracy_tags, "EXPECT_LE(std::abs(lag - truth), 0.10);");
  r = run();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("tag claims: 0 candidate(s) to review, 0 looser bound(s)"), std::string::npos) << r.output;
  // A bound the file never mentions, with no looser literal tolerance (checked, say, through a named constant or a
  // tool's verdict): a candidate to review, not a failure; the 0.3 ms of a latency requirement alike.
  write_test(kVerifies + "(\"LLR-EST-061\", \"HLR-PUB-001\");", "EXPECT_TRUE(within_bound(lag, truth));");
  r = run();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("candidate: tests/accuracy_test.cpp: Accuracy.Angles names LLR-EST-061 (0.1 deg), which "
                          "the file never mentions"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("names HLR-PUB-001 (0.3 ms)"), std::string::npos) << r.output;
  // An interface-only tag claims nothing of the bound.
  write_test(kVerifies + "(\"HLR-PUB-001\"); " + kInterfaceOnly + "(\"LLR-EST-061\");",
             "EXPECT_NEAR(lag, truth, 0.5);");
  r = run();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("LLR-EST-061"), std::string::npos) << r.output;
}
