// make_package.py --mcdc-only (issue 20 item 5): the core's MC/DC alone, judged as the package judges it, on a small
// tree made here with an llvm-cov export written by hand (--reuse-test-run: nothing is built or run), so that a
// helper working on the MC/DC of the core can trust a "met" of this mode to be a pass of the package's MC/DC.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;
using rsms::test::write_text_file;

namespace {

class McdcOnly : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsms::test::fresh_temp_dir("rsms-mcdc-only-");
    write_text_file(root_ / "certification/coverage/scope.txt",
                    "airborne components/\ncore components/estimation/solver.cpp\n");
    write_text_file(root_ / "components/estimation/solver.cpp",
                    "if (a > 0 && b > 0) x();\nif (c || d || e || f || g || h || i || j) y();\n");
  }
  void TearDown() override { fs::remove_all(root_); }

  // The export: decision 1 (line 1) with the flags of its two conditions, decision 2 (line 2) all eight shown.
  void write_export(const std::string& decision_1_flags) {
    const std::string source = (root_ / "components/estimation/solver.cpp").string();
    write_text_file(root_ / "mcdc/mcdc.json",
                    "{\"data\": [{\"files\": [{\"filename\": \"" + source +
                        "\", \"branches\": [[1, 5, 1, 10, 2, 1, 0, 0, 6], [1, 14, 1, 19, 1, 1, 0, 0, 6]], "
                        "\"mcdc_records\": [[1, 5, 1, 19, 0, 5, [" +
                        decision_1_flags +
                        "]], [2, 5, 2, 46, 0, 5, [true, true, true, true, true, true, true, true]]]}]}]}");
    write_text_file(root_ / "mcdc/mcdc-unsupported.json", "[]\n");
  }
  rsms::test::ProcessResult run(std::vector<std::string> args) {
    args.insert(args.begin(), {RSMS_MAKE_PACKAGE_PATH, "--source", root_.string()});
    return rsms::test::run_process(RSMS_PYTHON, args);
  }
  rsms::test::ProcessResult judge() {
    return run({"--mcdc-only", "--reuse-test-run", "--mcdc-build", (root_ / "mcdc").string()});
  }

  fs::path root_;
};

}  // namespace

TEST_F(McdcOnly, MetOnlyAtTheTargetWithEveryConditionNotShownJustifiedByAnMcdcRow) {
  RSMS_VERIFIES("LLR-CERT-014", "HLR-EVD-001");
  // 9 of 10 conditions (90.0 %, the target), C2 of line 1 not shown and not justified: NOT met, naming it.
  write_export("true, false");
  auto r = judge();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("core MC/DC 90.0 % (9/10 conditions of 2 decisions shown independent; target 90.0 %), "
                          "1 region(s), 1 unjustified"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("  components/estimation/solver.cpp: 9/10 conditions, 2 decisions"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("UNJUSTIFIED: components/estimation/solver.cpp:1: C2 `b > 0` of 2 conditions not shown "
                          "independent: if (a > 0 && b > 0) x();"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("MC/DC NOT met"), std::string::npos) << r.output;
  // A statement/branch justification does not answer for a condition (as in the trace tool); an MC/DC one does.
  write_text_file(root_ / "certification/coverage/justifications.csv",
                  "file,match,reason\ncomponents/estimation/solver.cpp,if (a > 0 && b > 0),Both branches are taken.\n");
  EXPECT_EQ(judge().exit_code, 1);
  write_text_file(root_ / "certification/coverage/justifications.csv",
                  "file,match,reason\ncomponents/estimation/solver.cpp,if (a > 0 && b > 0),"
                  "\"MC/DC: b > 0 is false only when a > 0 is.\"\n");
  r = judge();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  justified: components/estimation/solver.cpp:1: C2 `b > 0`"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("MC/DC met"), std::string::npos) << r.output;
  // Justified but below the target (8 of 10: neither condition of line 1 shown): NOT met.
  write_export("false, false");
  r = judge();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("core MC/DC 80.0 % (8/10"), std::string::npos) << r.output;
  // No export in the folder: nothing to judge, never a pass.
  fs::remove(root_ / "mcdc/mcdc.json");
  r = judge();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no export"), std::string::npos) << r.output;
}

TEST_F(McdcOnly, TheModeNeedsItsBuildFolderAndThePackageItsBuild) {
  RSMS_VERIFIES_INTERFACE_ONLY("LLR-CERT-014");
  auto r = run({"--mcdc-only"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--mcdc-only needs --mcdc-build"), std::string::npos) << r.output;
  r = run({});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--build and --rsms are required"), std::string::npos) << r.output;
}
