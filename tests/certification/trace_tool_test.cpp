// The trace tool (certification/tools/trace_matrix.py) on small project trees made here: it must trace a
// consistent tree without a gap, count what it finds in trace-summary.json, and fail in strict mode on each
// kind of gap (a tag removed, a failing test, a requirement without a test or record, coverage, campaigns), and
// give a requirement PASSED only when each of its tests ran and passed and one is more than an interface check.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;

namespace {

using rsms::test::write_text_file;

// How a test case ended, as gtest writes it: passed, failed (a <failure>) or skipped (GTEST_SKIP: result="skipped"
// and a <skipped> element; RequirementTag.SkippedTestIsRecordedAsSkipped shows gtest writing it).
enum class Outcome { kPassed, kFailed, kSkipped };

// `property` is the tag macro's XML property: "requirements" (RSMS_VERIFIES) or "interface_only_requirements".
std::string testcase_xml(const std::string& suite, const std::string& name, const std::string& ids,
                         Outcome outcome = Outcome::kPassed, const std::string& message = "",
                         const std::string& property = "requirements") {
  const bool skipped = outcome == Outcome::kSkipped;
  return "<?xml version=\"1.0\"?><testsuites><testsuite name=\"" + suite + "\"><testcase name=\"" + name +
         "\" classname=\"" + suite + "\" status=\"run\" result=\"" + (skipped ? "skipped" : "completed") +
         "\" time=\"0.01\"><properties><property name=\"" + property + "\" value=\"" + ids + "\"/></properties>" +
         (outcome == Outcome::kFailed ? "<failure message=\"" + message + "\"/>" : "") +
         (skipped ? "<skipped message=\"" + message + "\"/>" : "") + "</testcase></testsuite></testsuites>";
}

// One HLR, two LLRs (one by test, one by review with its record), two tests and their passing results.
class TraceTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsms::test::fresh_temp_dir("rsms-trace-");
    write_text_file(root_ / "certification/requirements/hlr.csv",
                    "id,component,parent,verification,text,rationale\n"
                    "HLR-ACC-001,system,,test,\"RSMS shall measure, within 0.5 deg.\",Paper Table 1.\n");
    write_text_file(root_ / "certification/requirements/llr.csv",
                    "id,component,parent,verification,text,rationale\n"
                    "LLR-EST-001,components/estimation,HLR-ACC-001,test,The solver shall fit.,Why.\n"
                    "LLR-EST-002,components/estimation,HLR-ACC-001,review,The solver shall be pure.,Why.\n");
    write_text_file(root_ / "docs/requirements.md", "| ID | text |\n| --- | --- |\n| HLR-ACC-001 | measure |\n");
    write_text_file(root_ / "components/estimation/docs/README.md",
                    "# Estimation\n\n## Purity review\n\n| ID | text |\n| --- | --- |\n| LLR-EST-001 | fit |\n"
                    "| LLR-EST-002 | pure |\n");
    write_text_file(root_ / "certification/reviews/records.csv",
                    "id,record,outcome,summary\n"
                    "LLR-EST-002,components/estimation/docs/README.md#Purity review,pass,No I/O in the solver.\n");
    write_test("solver_test.cpp", "Solver", "Fits", "RSMS_VERIFIES(\"HLR-ACC-001\", \"LLR-EST-001\");");
    write_test("solver_more_test.cpp", "Solver", "FitsAgain", "RSMS_VERIFIES(\"LLR-EST-001\");");
    write_result("Solver", "Fits", "HLR-ACC-001 LLR-EST-001");
    write_result("Solver", "FitsAgain", "LLR-EST-001");
  }
  void TearDown() override { fs::remove_all(root_); }

  void write_test(const std::string& file, const std::string& suite, const std::string& name,
                  const std::string& tag_line) {
    write_text_file(root_ / "tests" / file,
                    "TEST(" + suite + ", " + name + ") {\n  " + tag_line + "\n  EXPECT_TRUE(true);\n}\n");
  }
  void write_result(const std::string& suite, const std::string& name, const std::string& ids,
                    Outcome outcome = Outcome::kPassed, const std::string& message = "",
                    const std::string& property = "requirements") {
    // File names as XML_OUTPUT_DIR makes them; '/' of a parameterised test's name becomes '.'.
    std::string file = suite + "." + name + ".xml";
    std::replace(file.begin(), file.end(), '/', '.');
    write_text_file(root_ / "results" / file, testcase_xml(suite, name, ids, outcome, message, property));
  }

  rsms::test::ProcessResult trace(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{RSMS_TRACE_TOOL_PATH,         "--root", root_.string(),           "--results",
                                  (root_ / "results").string(), "--out",  (root_ / "out").string(), "--strict"};
    args.insert(args.end(), extra.begin(), extra.end());
    return rsms::test::run_process(RSMS_PYTHON, args);
  }
  std::string summary() const { return rsms::test::read_text_file((root_ / "out/trace-summary.json").string()); }
  // trace-summary.json as JSON: one count of it, an integer.
  nlohmann::json summary_json() const {
    return rsms::test::read_json_file((root_ / "out/trace-summary.json").string());
  }
  long long count(const std::string& key) const { return summary_json().at(key).get<long long>(); }
  // trace-matrix.csv holds `row` (HLR,LLR,method,test,test verdict,requirement verdict); the matrix is the message.
  ::testing::AssertionResult matrix_has(const std::string& row) const {
    const std::string matrix = rsms::test::read_text_file((root_ / "out/trace-matrix.csv").string());
    if (matrix.find(row) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "no row " << row << " in\n" << matrix;
  }

  fs::path root_;
};

}  // namespace

TEST_F(TraceTree, ConsistentTreeHasNoGapAndTheSummaryCountsIt) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-003", "LLR-CERT-004");
  const auto r = trace();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string s = summary();
  const nlohmann::json j = summary_json();
  EXPECT_EQ(j.at("requirements").get<long long>(), 3) << s;
  EXPECT_EQ(j.at("requirements_without_test").get<long long>(), 0) << s;
  EXPECT_EQ(j.at("requirements_without_record").get<long long>(), 0) << s;
  EXPECT_EQ(j.at("tests").get<long long>(), 2) << s;
  EXPECT_EQ(j.at("test_cases_run").get<long long>(), 2) << s;
  EXPECT_EQ(j.at("tests_without_requirement").get<long long>(), 0) << s;
  EXPECT_EQ(j.at("failing_tests").get<long long>(), 0) << s;
  EXPECT_EQ(j.at("gaps").get<long long>(), 0) << s;
  // No coverage data here: each figure is there, for the core and the airborne code, and null.
  for (const char* figure : {"statement_coverage_pct", "branch_coverage_pct"}) {
    for (const char* part : {"core", "airborne"}) {
      EXPECT_TRUE(j.at(figure).at(part).is_null()) << figure << "." << part << " in " << s;
    }
  }
  // The matrix links the HLR to its LLRs and each to its tests with their verdicts.
  const std::string matrix = rsms::test::read_text_file((root_ / "out/trace-matrix.csv").string());
  EXPECT_NE(matrix.find("HLR-ACC-001,LLR-EST-001,test,Solver.FitsAgain,passed,PASSED"), std::string::npos) << matrix;
  EXPECT_NE(matrix.find("HLR-ACC-001,LLR-EST-002,review,-,-,PASSED"), std::string::npos) << matrix;
  const std::string md = rsms::test::read_text_file((root_ / "out/report.md").string());
  const std::string html = rsms::test::read_text_file((root_ / "out/report.html").string());
  EXPECT_NE(md.find("PASSED: no gap"), std::string::npos) << md;
  EXPECT_NE(html.find("<td class=\"PASSED\">PASSED</td>"), std::string::npos);
  EXPECT_NE(md.find("## Configuration tested"), std::string::npos);
}

TEST_F(TraceTree, RemovingATestsTagFails) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-004");
  write_test("solver_more_test.cpp", "Solver", "FitsAgain", "// tag removed");
  write_result("Solver", "FitsAgain", "");
  const auto r = trace();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("tests_without_requirement: Solver.FitsAgain"), std::string::npos) << r.output;
  EXPECT_EQ(count("tests_without_requirement"), 1) << summary();
}

TEST_F(TraceTree, RemovingTheOnlyTagOfARequirementLeavesItWithoutATest) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-004");
  write_test("solver_test.cpp", "Solver", "Fits", "RSMS_VERIFIES(\"LLR-EST-001\");");
  write_result("Solver", "Fits", "LLR-EST-001");
  const auto r = trace();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("requirements_without_test: HLR-ACC-001"), std::string::npos) << r.output;
  EXPECT_EQ(count("requirements_without_test"), 1) << summary();
  // Without --strict the report is written and the gap listed, but the exit status is 0.
  std::vector<std::string> args{RSMS_TRACE_TOOL_PATH, "--root", root_.string(), "--out", (root_ / "out2").string()};
  const auto lenient = rsms::test::run_process(RSMS_PYTHON, args);
  EXPECT_EQ(lenient.exit_code, 0) << lenient.output;
  EXPECT_NE(lenient.output.find("gaps: 1"), std::string::npos) << lenient.output;
}

TEST_F(TraceTree, AFailingTestInTheResultsFails) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-004");
  write_result("Solver", "FitsAgain", "LLR-EST-001", Outcome::kFailed, "Expected equality of these values");
  const auto r = trace();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("failing_tests: Solver.FitsAgain"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("failing_requirements: LLR-EST-001"), std::string::npos) << r.output;
  EXPECT_EQ(count("failing_tests"), 1) << summary();
  const std::string md = rsms::test::read_text_file((root_ / "out/report.md").string());
  EXPECT_NE(md.find("Expected equality of these values"), std::string::npos) << md;
}

TEST_F(TraceTree, AReviewRequirementNeedsARecordThatPointsAtAnExistingSection) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-004", "LLR-CERT-005");
  write_text_file(
      root_ / "certification/reviews/records.csv",
      "id,record,outcome,summary\nLLR-EST-002,components/estimation/docs/README.md#No such section,pass,x\n");
  auto r = trace();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("has no heading 'No such section'"), std::string::npos) << r.output;
  write_text_file(root_ / "certification/reviews/records.csv", "id,record,outcome,summary\n");
  r = trace();
  EXPECT_EQ(r.exit_code, 0) << "a test run is not judged on records: " << r.output;
  r = trace({"--complete"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("requirements_without_record: LLR-EST-002"), std::string::npos) << r.output;
}

TEST_F(TraceTree, CompletePackageNeedsEveryTestRunCoverageOnTargetAndTheCampaigns) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-005", "LLR-CERT-006");
  fs::remove(root_ / "results/Solver.FitsAgain.xml");
  // The core: one file, 9 of 10 statements and 3 of 4 branches covered; its uncovered line is justified.
  write_text_file(root_ / "certification/coverage/scope.txt",
                  "airborne components/\ncore components/estimation/solver.cpp\n");
  write_text_file(root_ / "certification/coverage/justifications.csv",
                  "file,match,reason\ncomponents/estimation/solver.cpp,defensive(),Unreachable by construction.\n");
  std::string solver, lines;
  for (int i = 1; i <= 10; ++i) {
    solver += i == 10 ? "defensive();\n" : "x();\n";
    lines += std::string(i > 1 ? ", " : "") + "{\"line_number\": " + std::to_string(i) +
             ", \"count\": " + (i == 10 ? "0" : "1") + ", \"branches\": " +
             (i == 1   ? "[{\"count\": 1}, {\"count\": 1}]"
              : i == 2 ? "[{\"count\": 1}, {\"count\": 0}]"
                       : "[]") +
             "}";
  }
  write_text_file(root_ / "components/estimation/solver.cpp", solver);
  write_text_file(root_ / "coverage.json",
                  "{\"files\": [{\"file\": \"components/estimation/solver.cpp\", \"lines\": [" + lines +
                      "]}, {\"file\": \"components/acquisition/link.cpp\", \"lines\": "
                      "[{\"line_number\": 1, \"count\": 0, \"branches\": []}]}]}");
  const auto r = trace({"--complete", "--coverage-json", (root_ / "coverage.json").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("tests_not_run: Solver.FitsAgain"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("core statement coverage"), std::string::npos) << "90.0 % meets the target: " << r.output;
  EXPECT_NE(r.output.find("core branch coverage 75.0 % < 80.0 %"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unjustified_regions: components/estimation/solver.cpp:2 (branches 1/2 taken)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("solver.cpp:10"), std::string::npos) << "line 10 is justified: " << r.output;
  EXPECT_NE(r.output.find("accuracy campaign images pattern C missing"), std::string::npos) << r.output;
  const std::string s = summary();
  const nlohmann::json j = summary_json();
  EXPECT_EQ(j.at("statement_coverage_pct").at("core").get<double>(), 90.0) << s;
  EXPECT_EQ(j.at("statement_coverage_pct").at("airborne").get<double>(), 81.8) << "9 of 11 airborne statements: " << s;
  EXPECT_TRUE(j.at("coverage_per_component").at("components/acquisition").is_object()) << "per component: " << s;
}

// Issue 22: the core's figures come from the core's own tests run alone (--core-coverage-json), not from the whole
// suite, whose reach into the core depends on the run; a second run of those tests that disagrees is a gap.
TEST_F(TraceTree, TheCoreIsMeasuredByItsOwnTestsAndTwoRunsThatDisagreeAreAGap) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-011");
  write_text_file(root_ / "certification/coverage/scope.txt",
                  "airborne components/\ncore components/estimation/solver.cpp\ncore-tests rsms_solver_tests\n");
  write_text_file(root_ / "certification/coverage/justifications.csv",
                  "file,match,reason\ncomponents/estimation/solver.cpp,defensive(),Unreachable by construction.\n");
  std::string solver;
  for (int i = 1; i <= 10; ++i) solver += i == 10 ? "defensive();\n" : "x();\n";
  write_text_file(root_ / "components/estimation/solver.cpp", solver);
  // covered_to: the last covered line; second_branch: line 1's second branch taken.
  auto coverage = [&](const std::string& name, int covered_to, bool second_branch) {
    std::string lines;
    for (int i = 1; i <= 10; ++i) {
      lines += std::string(i > 1 ? ", " : "") + "{\"line_number\": " + std::to_string(i) +
               ", \"count\": " + (i <= covered_to ? "3" : "0") + ", \"branches\": " +
               (i == 1 ? std::string("[{\"count\": 1}, {\"count\": ") + (second_branch ? "1" : "0") + "}]" : "[]") +
               "}";
    }
    write_text_file(root_ / name,
                    "{\"files\": [{\"file\": \"components/estimation/solver.cpp\", \"lines\": [" + lines + "]}]}");
    return (root_ / name).string();
  };
  const std::string suite = coverage("suite.json", 10, true);  // the whole suite happened to reach everything
  const std::string core = coverage("core-1.json", 9, true);
  auto r = trace({"--complete", "--coverage-json", suite, "--core-coverage-json", core, "--core-coverage-repeat-json",
                  coverage("core-2.json", 9, true)});
  EXPECT_EQ(r.output.find("core coverage differs"), std::string::npos) << r.output;
  std::string s = summary();
  nlohmann::json j = summary_json();
  EXPECT_EQ(j.at("statement_coverage_pct").at("core").get<double>(), 90.0)
      << "the core's own tests' 9 of 10, not the suite's 10: " << s;
  EXPECT_EQ(j.at("statement_coverage_pct").at("airborne").get<double>(), 100.0)
      << "the airborne figure is the suite's: " << s;
  EXPECT_TRUE(j.at("core_coverage_deterministic").get<bool>()) << s;
  EXPECT_EQ(j.at("core_coverage_measured_by").get<std::string>(), "core tests alone") << s;
  // The second run took one branch the first did not: the package fails on it, naming the line.
  r = trace({"--complete", "--coverage-json", suite, "--core-coverage-json", core, "--core-coverage-repeat-json",
             coverage("core-3.json", 9, false)});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("core coverage differs between two runs of the core tests: "
                          "components/estimation/solver.cpp:1 branch 1 taken in run 1 only"),
            std::string::npos)
      << r.output;
  s = summary();
  EXPECT_FALSE(summary_json().at("core_coverage_deterministic").get<bool>()) << s;
  // So does a statement.
  r = trace({"--complete", "--coverage-json", suite, "--core-coverage-json", core, "--core-coverage-repeat-json",
             coverage("core-4.json", 8, true)});
  EXPECT_NE(r.output.find("components/estimation/solver.cpp:9 statement covered in run 1 only"), std::string::npos)
      << r.output;
}

// MC/DC of the core (issue 20 item 5): llvm-cov's export gives per decision whether each condition was shown to act
// alone; the trace tool counts conditions, lists each decision with one that was not as an `mcdc` region needing an
// MC/DC justification of its own, and under --complete a package without the export has a gap.
TEST_F(TraceTree, TheCoresMcdcCountsConditionsShownIndependentAndEachUncoveredOneNeedsAJustification) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-030");
  write_text_file(root_ / "certification/coverage/scope.txt",
                  "airborne components/\ncore components/estimation/solver.cpp\n");
  write_text_file(root_ / "components/estimation/solver.cpp",
                  "if (a > 0 && b > 0) x();\nif (c || d || e || f || g || h || i || j) y();\n");
  write_text_file(root_ / "coverage.json",
                  "{\"files\": [{\"file\": \"components/estimation/solver.cpp\", \"lines\": ["
                  "{\"line_number\": 1, \"count\": 2, \"branches\": []}, "
                  "{\"line_number\": 2, \"count\": 2, \"branches\": []}]}]}");
  // Decision 1: two conditions, the second (b > 0) never shown to change the outcome alone; decision 2: eight
  // conditions, all shown. 9 of 10 conditions. The branch regions (kind 6) locate the conditions of decision 1.
  const std::string source = (root_ / "components/estimation/solver.cpp").string();
  write_text_file(root_ / "mcdc.json",
                  "{\"data\": [{\"files\": [{\"filename\": \"" + source +
                      "\", \"branches\": [[1, 5, 1, 10, 2, 1, 0, 0, 6], [1, 14, 1, 19, 1, 1, 0, 0, "
                      "6]], \"mcdc_records\": [[1, 5, 1, 19, 0, 5, [true, false]], [2, 5, 2, 46, "
                      "0, 5, [true, true, true, true, true, true, true, true]]]}]}]}");
  const std::vector<std::string> args{"--complete", "--coverage-json", (root_ / "coverage.json").string(),
                                      "--mcdc-json", (root_ / "mcdc.json").string()};
  auto r = trace(args);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string region =
      "unjustified_regions: components/estimation/solver.cpp:1 (mcdc: C2 `b > 0` of 2 conditions not shown "
      "independent): if (a > 0 && b > 0) x();";
  EXPECT_NE(r.output.find(region), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("solver.cpp:2"), std::string::npos) << "decision 2 is covered: " << r.output;
  EXPECT_EQ(r.output.find("core MC/DC"), std::string::npos) << "90.0 % meets the target: " << r.output;
  std::string s = summary();
  EXPECT_NE(s.find("\"mcdc_coverage_pct\": {\n  \"core\": 90.0\n }"), std::string::npos) << s;
  EXPECT_NE(s.find("\"conditions\": 10"), std::string::npos) << s;
  EXPECT_NE(s.find("\"conditions_covered\": 9"), std::string::npos) << s;
  const std::string md = rsms::test::read_text_file((root_ / "out/report.md").string());
  EXPECT_NE(md.find("MC/DC core (%, conditions shown independent) | 90.0"), std::string::npos) << md;
  // A justification written for branches (its reason not MC/DC's) does not answer for a condition; an MC/DC one does.
  write_text_file(root_ / "certification/coverage/justifications.csv",
                  "file,match,reason\n"
                  "components/estimation/solver.cpp,if (a > 0 && b > 0),Both branches are taken.\n");
  r = trace(args);
  EXPECT_NE(r.output.find(region), std::string::npos) << r.output;
  write_text_file(root_ / "certification/coverage/justifications.csv",
                  "file,match,reason\n"
                  "components/estimation/solver.cpp,if (a > 0 && b > 0),\"MC/DC: b > 0 is false only when a > 0 "
                  "is.\"\n");
  r = trace(args);
  EXPECT_EQ(r.output.find("unjustified_regions"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("no longer"), std::string::npos) << r.output;
  // Below the target: a gap naming the figure.
  write_text_file(root_ / "mcdc.json", "{\"data\": [{\"files\": [{\"filename\": \"" + source +
                                           "\", \"branches\": [], \"mcdc_records\": [[1, 5, 1, 19, 0, 5, [true, "
                                           "false]]]}]}]}");
  r = trace(args);
  EXPECT_NE(r.output.find("coverage: core MC/DC 50.0 % < 90.0 %"), std::string::npos) << r.output;
  // No export: MC/DC was not measured, a gap of the package, with the reason make_package.py gives.
  r = trace(
      {"--complete", "--coverage-json", (root_ / "coverage.json").string(), "--mcdc-missing", "clang++-19 not found"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("coverage: core MC/DC not measured: clang++-19 not found"), std::string::npos) << r.output;
  EXPECT_NE(rsms::test::read_text_file((root_ / "out/report.md").string()).find("MC/DC of the core: NOT MEASURED"),
            std::string::npos);
  s = summary();
  EXPECT_NE(s.find("\"mcdc_coverage_pct\": {\n  \"core\": null\n }"), std::string::npos) << s;
  r = trace({"--complete", "--coverage-json", (root_ / "coverage.json").string()});
  EXPECT_NE(r.output.find("coverage: core MC/DC not measured: no MC/DC export"), std::string::npos) << r.output;
}

// HLR-FLT-001 rests on what the fault campaign saw (issue 20 item 2): its own verdict, its completeness, the
// streams resuming, and each fault's verdict; a fault not injected passes only when the plan made it optional, and
// a report without verdicts (what the campaign wrote before they existed, `passed: true` at 0 == 0) passes nothing.
TEST_F(TraceTree, TheFaultCampaignsEvidenceIsEachFaultsVerdictAndTheCampaignsOwn) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-012");
  write_text_file(root_ / "certification/requirements/hlr.csv",
                  "id,component,parent,verification,text,rationale\n"
                  "HLR-ACC-001,system,,test,\"RSMS shall measure, within 0.5 deg.\",Paper Table 1.\n"
                  "HLR-FLT-001,system,,test,RSMS shall detect every fault.,Fault model.\n");
  write_text_file(root_ / "docs/requirements.md", "| ID |\n| --- |\n| HLR-ACC-001 |\n| HLR-FLT-001 |\n");
  write_test("fault_test.cpp", "Faults", "Detected", "RSMS_VERIFIES(\"HLR-FLT-001\");");
  write_result("Faults", "Detected", "HLR-FLT-001");
  auto campaign = [&](const std::string& name, const std::string& passed, const std::string& partition) {
    write_text_file(root_ / name, "{\"samples\": 700, \"wrong\": 0, \"counters_add_up\": true, \"passed\": " + passed +
                                      ", \"complete\": true, \"not_resumed\": 0, \"faults\": ["
                                      "{\"name\": \"stall\", \"verdict\": \"DETECTED\"}, "
                                      "{\"name\": \"byte errors\", \"verdict\": \"NOTHING DAMAGED\"}, " +
                                      partition + "]}");
    return trace({"--complete", "--fault-campaign", (root_ / name).string()});  // campaigns are the package's
  };
  auto r =
      campaign("optional.json", "true", "{\"name\": \"partition\", \"verdict\": \"NOT INJECTED\", \"optional\": true}");
  EXPECT_EQ(r.output.find("failing_requirements: HLR-FLT-001"), std::string::npos) << r.output;
  const std::string md = rsms::test::read_text_file((root_ / "out/report.md").string());
  EXPECT_NE(md.find("fault partition: NOT INJECTED (optional)"), std::string::npos) << md;
  r = campaign("required.json", "false",
               "{\"name\": \"partition\", \"verdict\": \"NOT INJECTED\", \"optional\": false}");
  EXPECT_NE(r.output.find("failing_requirements: HLR-FLT-001"), std::string::npos) << r.output;
  // The old report: every count at zero agrees with itself, no verdict anywhere.
  r = campaign("old.json", "true", "{\"name\": \"partition\", \"injected\": false, \"detected\": false}");
  EXPECT_NE(r.output.find("failing_requirements: HLR-FLT-001"), std::string::npos) << r.output;
}

// The seed sweep (issue 20 item 4): 20 noise seeds of Table 3 per pattern at 0.05 and 0.1 px. The report shows the
// distribution of each seed's max |error|; the mandatory bound must hold on every seed (a seed with a case INVALID
// misses it), the desired one is counted; a sweep short of its seeds does not pass.
TEST_F(TraceTree, TheSeedSweepShowsTheDistributionAndEverySeedMustMeetTheMandatoryBound) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-013");
  // seed 7 of pattern B at 0.1 px: pitch 0.3 deg (misses 0.1, meets 0.5); `bad_seed` gets a case INVALID.
  auto sweep = [&](const std::string& folder, int seeds, int bad_seed) {
    std::vector<std::string> args{"--complete"};
    for (const char pattern : std::string("ABC")) {
      for (const char* noise : {"0.05", "0.1"}) {
        for (int seed = 1; seed <= seeds; ++seed) {
          const bool slow = pattern == 'B' && std::string(noise) == "0.1" && seed == 7;
          const bool invalid = pattern == 'C' && std::string(noise) == "0.1" && seed == bad_seed;
          const fs::path f = root_ / folder / (std::string(1, pattern) + noise + "-" + std::to_string(seed) + ".json");
          write_text_file(f, "{\"mode\": \"centroids\", \"pattern\": \"" + std::string(1, pattern) +
                                 "\", \"noise_px\": " + noise + ", \"seed\": " + std::to_string(seed) +
                                 ", \"cases\": [], \"summary\": {\"cases\": 40, \"invalid\": " + (invalid ? "1" : "0") +
                                 ", \"max_abs_error_deg\": {\"lag\": 0.02, \"flap\": 0.03, \"pitch\": " +
                                 (slow ? "0.3" : "0.05") + "}}}");
          args.insert(args.end(), {"--seed-sweep", f.string()});
        }
      }
    }
    return trace(args);
  };
  auto r = sweep("good", 20, 0);
  EXPECT_EQ(r.output.find("failing_requirements: HLR-ACC-001"), std::string::npos) << r.output;
  const std::string md = rsms::test::read_text_file((root_ / "out/report.md").string());
  EXPECT_NE(md.find("| B | 0.1 | 20 | 0.020 / 0.020 / 0.020 | 0.030 / 0.030 / 0.030 | 0.050 / 0.050 / 0.300 | 0 | "
                    "0 of 20 | 1 of 20 |"),
            std::string::npos)
      << md;
  r = sweep("one-invalid", 20, 12);
  EXPECT_NE(r.output.find("failing_requirements: HLR-ACC-001"), std::string::npos) << r.output;
  r = sweep("short", 19, 0);
  EXPECT_NE(r.output.find("failing_requirements: HLR-ACC-001"), std::string::npos) << r.output;
}

TEST_F(TraceTree, CampaignsAreShownBesideThePaperAndAFailingOneFailsItsRequirement) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-007");
  write_text_file(root_ / "certification/requirements/hlr.csv",
                  "id,component,parent,verification,text,rationale\n"
                  "HLR-ACC-001,system,,test,\"RSMS shall measure, within 0.5 deg.\",Paper Table 1.\n"
                  "HLR-RNG-001,system,,test,RSMS shall measure every pose of Table 3.,Paper Table 3.\n");
  write_text_file(root_ / "docs/requirements.md", "| ID |\n| --- |\n| HLR-ACC-001 |\n| HLR-RNG-001 |\n");
  write_test("solver_test.cpp", "Solver", "Fits", "RSMS_VERIFIES(\"HLR-ACC-001\", \"HLR-RNG-001\", \"LLR-EST-001\");");
  write_result("Solver", "Fits", "HLR-ACC-001 HLR-RNG-001 LLR-EST-001");
  auto campaign = [&](const std::string& name, double pitch_error, bool second_case_invalid) {
    const std::string second =
        second_case_invalid
            ? "{\"case\": 2, \"status\": \"INVALID\", \"error_deg\": {\"lag\": 9, \"flap\": 9, \"pitch\": 9}}"
            : "{\"case\": 2, \"status\": \"VALID\", \"error_deg\": {\"lag\": 0, \"flap\": 0, \"pitch\": 0}}";
    write_text_file(root_ / name,
                    "{\"mode\": \"images\", \"pattern\": \"C\", \"sun\": \"none\", \"cases\": ["
                    "{\"case\": 1, \"status\": \"VALID\", \"error_deg\": {\"lag\": -0.02, \"flap\": 0.01, \"pitch\": " +
                        std::to_string(pitch_error) + "}}," + second +
                        "],"
                        "\"summary\": {\"cases\": 2, \"valid\": " +
                        (second_case_invalid ? "1" : "2") +
                        ", \"recovered\": 0, \"invalid\": " + (second_case_invalid ? "1" : "0") +
                        ", \"wrong\": 0, "
                        "\"max_abs_error_deg\": {\"lag\": 0.02, \"flap\": 0.01, \"pitch\": " +
                        std::to_string(pitch_error) + "}, \"raw_blobs_wrong\": 0}}");
  };
  campaign("good.json", 0.05, false);
  auto r = trace({"--complete", "--campaign", (root_ / "good.json").string()});
  EXPECT_EQ(r.output.find("failing_requirements:"), std::string::npos) << r.output;
  campaign("one-invalid.json", 0.05, true);
  r = trace({"--complete", "--campaign", (root_ / "one-invalid.json").string()});
  const std::string md = rsms::test::read_text_file((root_ / "out/report.md").string());
  // Our signed max/min/mean over the cases not INVALID, the paper's Table 4 row for pattern C beside them.
  EXPECT_NE(md.find("| images C | sun none | max | -0.020 / 0.010 / 0.050 | 0.00 / 0.13 / 0.19 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("Not yet run: the fault campaign"), std::string::npos) << md;
  // One pose INVALID: the range requirement fails on it (every Table 3 pose must be measured), and so does the
  // accuracy bound, which the other pose's good error does not show for that pose (issue 20 item 4).
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("failing_requirements: HLR-RNG-001"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("failing_requirements: HLR-ACC-001"), std::string::npos) << r.output;
  campaign("bad.json", 0.7, false);
  r = trace({"--complete", "--campaign", (root_ / "bad.json").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("failing_requirements: HLR-ACC-001"), std::string::npos) << r.output;
}

// One test of LLR-EST-001 passes, the other was skipped (GTEST_SKIP), then did not run at all: a requirement is
// only as verified as its weakest test, so it is NOT RUN, not PASSED; a test run does not judge that (it may be
// partial, or lack root), the package does.
TEST_F(TraceTree, ARequirementWithOneTestPassedAndOneSkippedIsNotRunAndAGapOfThePackage) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-009", "LLR-CERT-005");
  write_result("Solver", "FitsAgain", "LLR-EST-001", Outcome::kSkipped, "needs root");
  auto r = trace();
  EXPECT_EQ(r.exit_code, 0) << "a test run is not judged on what it skipped: " << r.output;
  EXPECT_TRUE(matrix_has("HLR-ACC-001,LLR-EST-001,test,Solver.FitsAgain,skipped,NOT RUN"));
  EXPECT_TRUE(matrix_has("HLR-ACC-001,LLR-EST-001,test,Solver.Fits,passed,NOT RUN"));
  EXPECT_TRUE(matrix_has("HLR-ACC-001,-,test,Solver.Fits,passed,PASSED"));
  EXPECT_EQ(summary_json().at("requirements_by_verdict").at("NOT RUN").get<int>(), 1) << summary();
  r = trace({"--complete"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("requirements_not_verified: LLR-EST-001"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("requirements_not_verified: HLR-ACC-001"), std::string::npos) << r.output;
  fs::remove(root_ / "results/Solver.FitsAgain.xml");
  r = trace();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(matrix_has("HLR-ACC-001,LLR-EST-001,test,Solver.FitsAgain,not run,NOT RUN"));
}

// A parameterised test is one test of the sources with a case per instance: it passed only if every instance
// passed (the last instance read used to decide).
TEST_F(TraceTree, EveryInstanceOfAParameterisedTestMustPass) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-009", "LLR-CERT-004");
  fs::remove(root_ / "results/Solver.FitsAgain.xml");
  write_result("Widths/Solver", "FitsAgain/0", "LLR-EST-001", Outcome::kFailed, "instance 0 is off");
  write_result("Widths/Solver", "FitsAgain/1", "LLR-EST-001");
  auto r = trace();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("failing_tests: Solver.FitsAgain"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("failing_requirements: LLR-EST-001"), std::string::npos) << r.output;
  write_result("Widths/Solver", "FitsAgain/0", "LLR-EST-001", Outcome::kSkipped);
  r = trace();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(matrix_has("HLR-ACC-001,LLR-EST-001,test,Solver.FitsAgain,skipped,NOT RUN"));
}

// Both tests of LLR-EST-001 check only its interface (RSMS_VERIFIES_INTERFACE_ONLY): they pass, yet nothing
// tested its function, so it is INTERFACE ONLY and a gap of every strict run; one test of the function passes it.
TEST_F(TraceTree, ARequirementCheckedOnlyThroughItsInterfaceIsNotPassed) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-010", "LLR-CERT-004");
  write_test("solver_test.cpp", "Solver", "Fits",
             "RSMS_VERIFIES(\"HLR-ACC-001\");\n  RSMS_VERIFIES_INTERFACE_ONLY(\"LLR-EST-001\");");
  write_test("solver_more_test.cpp", "Solver", "FitsAgain", "RSMS_VERIFIES_INTERFACE_ONLY(\"LLR-EST-001\");");
  write_result("Solver", "FitsAgain", "LLR-EST-001", Outcome::kPassed, "", "interface_only_requirements");
  auto r = trace();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("requirements_only_interface_checked: LLR-EST-001"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("tests_without_requirement"), std::string::npos)
      << "an interface check names its requirement: " << r.output;
  EXPECT_TRUE(matrix_has("HLR-ACC-001,LLR-EST-001,test,Solver.FitsAgain,passed,INTERFACE ONLY"));
  EXPECT_TRUE(matrix_has("HLR-ACC-001,-,test,Solver.Fits,passed,PASSED"));
  EXPECT_EQ(count("requirements_only_interface_checked"), 1) << summary();
  const std::string md = rsms::test::read_text_file((root_ / "out/report.md").string());
  EXPECT_NE(md.find("Solver.FitsAgain (passed, interface only)"), std::string::npos) << md;
  write_test("solver_more_test.cpp", "Solver", "FitsAgain", "RSMS_VERIFIES(\"LLR-EST-001\");");
  write_result("Solver", "FitsAgain", "LLR-EST-001");
  r = trace();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(matrix_has("HLR-ACC-001,LLR-EST-001,test,Solver.FitsAgain,passed,PASSED"));
}
