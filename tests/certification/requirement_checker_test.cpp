// The requirement checker (certification/tools/check_requirements.py) on small project trees made here:
// it must pass a consistent tree and fail, naming the culprit, on each kind of drift.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;

namespace {

using rsms::test::write_text_file;

// A minimal consistent project: one HLR, one LLR, a docs table and a test naming the LLR.
class CheckerTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsms::test::fresh_temp_dir("rsms-checker-");
    write_text_file(root_ / "certification/requirements/hlr.csv",
                    "id,component,parent,verification,text,rationale\n"
                    "HLR-ACC-001,system,,test,\"RSMS shall measure, within 0.5 deg.\",Paper Table 1.\n");
    write_text_file(root_ / "certification/requirements/llr.csv",
                    "id,component,parent,verification,text,rationale\n"
                    "LLR-EST-001,components/estimation,HLR-ACC-001,test,The solver shall fit.,Why.\n");
    write_text_file(root_ / "docs/requirements.md", "| ID | text |\n| --- | --- |\n| HLR-ACC-001 | measure |\n");
    write_text_file(root_ / "components/estimation/docs/README.md",
                    "| ID | text |\n| --- | --- |\n| LLR-EST-001 | fit |\n");
    write_test("RSMS_VERIFIES(\"HLR-ACC-001\", \"LLR-EST-001\");");
  }
  void TearDown() override { fs::remove_all(root_); }

  void write_test(const std::string& tag_line) {
    write_text_file(root_ / "tests/solver_test.cpp",
                    "TEST(Solver, Fits) {\n  " + tag_line + "\n  EXPECT_TRUE(true);\n}\n");
  }

  rsms::test::ProcessResult check(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{RSMS_CHECKER_PATH, "--root", root_.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return rsms::test::run_process(RSMS_PYTHON, args);
  }

  fs::path root_;
};

}  // namespace

TEST_F(CheckerTree, ConsistentTreePasses) {
  RSMS_VERIFIES("LLR-CERT-002");
  const auto r = check({"--strict"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("errors: 0"), std::string::npos) << r.output;
}

TEST_F(CheckerTree, MadeUpIdFails) {
  RSMS_VERIFIES("LLR-CERT-002");
  write_test("RSMS_VERIFIES(\"LLR-EST-001\", \"LLR-EST-999\");");
  const auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("names unknown requirement LLR-EST-999"), std::string::npos) << r.output;
}

TEST_F(CheckerTree, MalformedIdFails) {
  RSMS_VERIFIES("LLR-CERT-002");
  write_test("RSMS_VERIFIES(\"LLR-EST-1\");");
  const auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("malformed requirement ID 'LLR-EST-1'"), std::string::npos) << r.output;
}

TEST_F(CheckerTree, UntaggedTestFails) {
  RSMS_VERIFIES("LLR-CERT-002");
  write_test("// no tag here");
  const auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("test Solver.Fits names no requirement"), std::string::npos) << r.output;
}

TEST_F(CheckerTree, BadRequirementDataFails) {
  RSMS_VERIFIES("LLR-CERT-002");
  write_text_file(root_ / "certification/requirements/llr.csv",
                  "id,component,parent,verification,text,rationale\n"
                  "LLR-EST-001,components/estimation,HLR-XYZ-001,inspection,The solver shall fit.,Why.\n");
  const auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("parent HLR-XYZ-001 is not a known HLR"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("verification 'inspection'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("llr.csv:2"), std::string::npos) << r.output;
}

TEST_F(CheckerTree, RequirementMissingFromDocsFails) {
  RSMS_VERIFIES("LLR-CERT-002");
  write_text_file(root_ / "components/estimation/docs/README.md", "no table yet\n");
  const auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("LLR-EST-001 is not in any requirement table"), std::string::npos) << r.output;
}

TEST_F(CheckerTree, UntestedRequirementFailsOnlyWhenStrict) {
  RSMS_VERIFIES("LLR-CERT-002");
  write_test("RSMS_VERIFIES(\"LLR-EST-001\");");  // HLR-ACC-001 is now named by no test
  const auto lenient = check();
  EXPECT_EQ(lenient.exit_code, 0) << lenient.output;
  EXPECT_NE(lenient.output.find("pending:"), std::string::npos) << lenient.output;
  const auto strict = check({"--strict"});
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_NE(strict.output.find("HLR-ACC-001 is verified by test but no test names it yet"), std::string::npos);
}

TEST_F(CheckerTree, UnknownIdInGtestXmlFails) {
  RSMS_VERIFIES("LLR-CERT-002");
  write_text_file(root_ / "results/solver_test.xml",
                  "<?xml version=\"1.0\"?><testsuites><testsuite name=\"Solver\">"
                  "<testcase name=\"Fits\" classname=\"Solver\" status=\"run\" result=\"completed\"><properties>"
                  "<property name=\"requirements\" value=\"LLR-EST-001 HLR-NOPE-001\"/></properties></testcase>"
                  "</testsuite></testsuites>");
  const auto r = check({"--results", (root_ / "results").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("names unknown requirement HLR-NOPE-001"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("result cases checked: 1"), std::string::npos) << r.output;
}

// RSMS_VERIFIES_INTERFACE_ONLY names requirements as RSMS_VERIFIES does (known, well formed; in the XML under
// its own property), so a test with only interface checks is tagged, not untagged.
TEST_F(CheckerTree, InterfaceOnlyTagNamesRequirementsInTheSourcesAndTheXml) {
  RSMS_VERIFIES("LLR-CERT-002", "LLR-CERT-010");
  write_test("RSMS_VERIFIES(\"HLR-ACC-001\");\n  RSMS_VERIFIES_INTERFACE_ONLY(\"LLR-EST-001\", \"LLR-EST-999\");");
  auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("names unknown requirement LLR-EST-999"), std::string::npos) << r.output;
  write_test("RSMS_VERIFIES_INTERFACE_ONLY(\"HLR-ACC-001\", \"LLR-EST-001\");");
  write_text_file(root_ / "results/solver_test.xml",
                  "<?xml version=\"1.0\"?><testsuites><testsuite name=\"Solver\">"
                  "<testcase name=\"Fits\" classname=\"Solver\" status=\"run\" result=\"completed\"><properties>"
                  "<property name=\"interface_only_requirements\" value=\"HLR-ACC-001 LLR-EST-001\"/></properties>"
                  "</testcase></testsuite></testsuites>");
  r = check({"--strict", "--results", (root_ / "results").string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("result cases checked: 1"), std::string::npos) << r.output;
}
