// The figure checker (certification/tools/check_figures.py) on small project trees made here, each a git
// repository of its own, and on the real tree: a figure a record quotes must carry a reference to a results file
// of a run at a commit of the history, and agree with it. The old failures are shown failing: a record quoting
// 19.4 us where the run measured 10.62 us, a results file naming a commit (cee829c) that is not in the history,
// and a figure with no reference at all.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;

namespace {

using rsms::test::write_text_file;

const std::string kRecordsHeader = "id,record,outcome,summary\n";

// A results file of run `id` at `commit`, with one figure: BM_Ours_Extract's median, 10.62 us.
std::string results_json(const std::string& id, const std::string& commit) {
  return "{\"run\": {\"id\": \"" + id +
         "\", \"what\": \"rsms_blob_extraction_bench\", \"command\": "
         "[\"build/bench/rsms_blob_extraction_bench --benchmark_filter=^BM_Ours_Extract$\"], \"commit\": \"" +
         commit +
         "\", \"tree_modified\": false, \"date\": \"2026-12-22T14:42:00Z\"},\n"
         " \"figures\": {\"BM_Ours_Extract.median_us\": {\"value\": 10.62, \"unit\": \"us\"},\n"
         "             \"memory.peak_kb\": {\"value\": 68396, \"unit\": \"kB\"}}}\n";
}

class FigureTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsms::test::fresh_temp_dir("rsms-figures-");
    write_text_file(root_ / "README.md", "# a tree\n");
    git({"init", "-q"});
    git({"add", "README.md"});
    git({"-c", "user.name=t", "-c", "user.email=t@example.org", "commit", "-q", "-m", "first"});
    const auto head = rsms::test::run_process(RSMS_GIT, {"-C", root_.string(), "rev-parse", "HEAD"});
    ASSERT_EQ(head.exit_code, 0) << head.output;
    commit_ = head.output.substr(0, 40);
    write_text_file(root_ / "certification/results/bench-2026-12-22.json", results_json("bench-2026-12-22", commit_));
    records(
        "LLR-CAM-007,reviews.md#x,pass,\"10.6 us [bench-2026-12-22#BM_Ours_Extract.median_us] per image "
        "`<= 50 us`, peak 68,396 kB [bench-2026-12-22#memory.peak_kb] (LLR-CAM-007, e9ac256, 2026-12-16).\"\n");
  }
  void TearDown() override { fs::remove_all(root_); }

  void git(const std::vector<std::string>& args) {
    std::vector<std::string> all{"-C", root_.string()};
    all.insert(all.end(), args.begin(), args.end());
    const auto r = rsms::test::run_process(RSMS_GIT, all);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  void records(const std::string& rows) {
    write_text_file(root_ / "certification/reviews/records.csv", kRecordsHeader + rows);
  }
  rsms::test::ProcessResult check(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{RSMS_FIGURE_CHECKER_PATH, "--root", root_.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return rsms::test::run_process(RSMS_PYTHON, args);
  }

  fs::path root_;
  std::string commit_;
};

}  // namespace

TEST_F(FigureTree, FiguresThatMatchTheirResultsFileAtACommitOfTheHistoryPass) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  const auto r = check();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 results file(s), 2 figure(s); 0 error(s)"), std::string::npos) << r.output;
  // A reference in a doc is checked the same way.
  write_text_file(root_ / "docs/notes.md", "Blob extraction: 10.62 us [bench-2026-12-22#BM_Ours_Extract.median_us].\n");
  EXPECT_EQ(check().exit_code, 0);
}

TEST_F(FigureTree, AQuotedFigureThatDiffersFromItsSourceFails) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  // The old LLR-CAM-007 record: 19.4 us where the run gave 10.6.
  records("LLR-CAM-007,reviews.md#x,pass,\"19.4 us [bench-2026-12-22#BM_Ours_Extract.median_us] per image.\"\n");
  auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("19.4 us [bench-2026-12-22#BM_Ours_Extract.median_us]: the source says 10.62 us"),
            std::string::npos)
      << r.output;
  // At the precision quoted: 10.6 and 11 match 10.62, 10.7 does not; the unit must be the source's.
  records("LLR-CAM-007,reviews.md#x,pass,\"11 us [bench-2026-12-22#BM_Ours_Extract.median_us].\"\n");
  EXPECT_EQ(check().exit_code, 0);
  records("LLR-CAM-007,reviews.md#x,pass,\"10.7 us [bench-2026-12-22#BM_Ours_Extract.median_us].\"\n");
  EXPECT_EQ(check().exit_code, 1);
  records("LLR-CAM-007,reviews.md#x,pass,\"10.6 ms [bench-2026-12-22#BM_Ours_Extract.median_us].\"\n");
  r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the source's unit is 'us'"), std::string::npos) << r.output;
  // In a doc as well.
  records("");
  write_text_file(root_ / "docs/notes.md", "Blob extraction: 19.4 us [bench-2026-12-22#BM_Ours_Extract.median_us].\n");
  r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("docs/notes.md:1"), std::string::npos) << r.output;
}

TEST_F(FigureTree, AResultsFileAtACommitNotInTheHistoryFails) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  // The run BENCHMARKS.md named: git cee829c4cdde, a commit that never landed.
  write_text_file(root_ / "certification/results/bench-2026-12-22.json",
                  results_json("bench-2026-12-22", "cee829c4cdde0123456789abcdef0123456789ab"));
  const auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("commit cee829c4cdde0123456789abcdef0123456789ab is not in the history"), std::string::npos)
      << r.output;
}

TEST_F(FigureTree, AReferenceThatDoesNotResolveFails) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  records("LLR-CAM-007,reviews.md#x,pass,\"10.6 us [bench-2026-12-19#BM_Ours_Extract.median_us].\"\n");
  auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no results file certification/results/bench-2026-12-19.json"), std::string::npos)
      << r.output;
  records("LLR-CAM-007,reviews.md#x,pass,\"10.6 us [bench-2026-12-22#BM_Ours_Extract.mean_us].\"\n");
  r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("has no figure 'BM_Ours_Extract.mean_us'"), std::string::npos) << r.output;
  // A results file without its run's commit, or named otherwise than its id, is refused.
  write_text_file(root_ / "certification/results/other.json",
                  "{\"run\": {\"id\": \"x\", \"what\": \"w\"}, \"figures\": {\"a\": 1}}\n");
  r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("\"run\" lacks command, commit, date"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run id 'x' must be the file's name 'other'"), std::string::npos) << r.output;
}

TEST_F(FigureTree, ANumberInARecordSummaryWithoutAReferenceFailsUnlessMarkedAsNoMeasurement) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  records("LLR-CAM-007,reviews.md#x,pass,\"19.4 us per image <= 50 us (2026-12-16).\"\n");
  auto r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("figures without a reference: 19.4, 50"), std::string::npos) << r.output;
  // A bound, a setting or a command in backticks; IDs, commits and dates are not measurements.
  records(
      "LLR-CAM-007,reviews.md#x,pass,\"`<= 50 us` at `N = 7` (`x --repetitions=5`); LLR-CAM-007, "
      "SCHED_FIFO, 3831775, e9ac256, 2026-12-16.\"\n");
  r = check();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // A number glued to its unit is still a number.
  records("LLR-CAM-007,reviews.md#x,pass,\"full run 1026s.\"\n");
  r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("figures without a reference: 1026s"), std::string::npos) << r.output;
}

TEST_F(FigureTree, ListedUnsourcedRecordsFailOnlyThePackageAndTheListOnlyShrinks) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  records("LLR-BLD-008,fuzz.md#x,pass,\"885 s in all.\"\n");
  write_text_file(root_ / "certification/results/unsourced.csv", "id,reason\nLLR-BLD-008,CI log not kept\n");
  auto r = check();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("unsourced figures 885"), std::string::npos) << r.output;
  r = check({"--complete"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  // Once the record is sourced, the entry must go.
  records("LLR-BLD-008,fuzz.md#x,pass,\"No finding.\"\n");
  r = check();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("remove the entry"), std::string::npos) << r.output;
}

TEST_F(FigureTree, WithoutTheHistoryTheCommitsAreUncheckedAndOnlyThePackageFails) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  fs::remove_all(root_ / ".git");
  auto r = check();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the commits of the results files are not checked"), std::string::npos) << r.output;
  r = check({"--complete"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
}

TEST(FigureChecker, EveryFigureOfTheRealTreeMatchesItsResultsFile) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  const auto r = rsms::test::run_process(RSMS_PYTHON, {RSMS_FIGURE_CHECKER_PATH, "--root", RSMS_SOURCE_ROOT});
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

namespace {

// One Google Benchmark median as bench/run's JSON holds it.
std::string gbench_median(const std::string& name, double cpu, double real, const std::string& unit) {
  return "{\"name\": \"" + name + "_median\", \"run_name\": \"" + name +
         "\", \"run_type\": \"aggregate\", \"aggregate_name\": \"median\", \"repetitions\": 5, \"cpu_time\": " +
         std::to_string(cpu) + ", \"real_time\": " + std::to_string(real) + ", \"time_unit\": \"" + unit + "\"}";
}

}  // namespace

// bench/summarize.py writes the run and its figures in the form the checker resolves, from raw outputs saved here
// (no benchmark runs): a results.json at a commit of the history is a results file as it is. Its tables say what
// a figure leaves out, compare the reprocessing peer thread for thread, and show the spread of a target met in one
// run and missed in another.
TEST_F(FigureTree, SummarizeWritesAResultsFileTheCheckerResolvesAndTablesThatSayWhatTheyCompare) {
  RSMS_VERIFIES("HLR-EVD-001", "LLR-CERT-020");
  const fs::path raw = root_ / "raw";
  write_text_file(raw / "rsms_blob_extraction_bench.json",
                  "{\"context\": {}, \"benchmarks\": [" + gbench_median("BM_Ours_Extract", 10.62, 15.0, "us") + "]}");
  write_text_file(raw / "rsms_replay_bench.json",
                  "{\"context\": {}, \"benchmarks\": [" +
                      gbench_median("BM_Reprocess_Recording/workers:0/real_time", 7.0, 135.0, "ms") + ", " +
                      gbench_median("BM_Reprocess_Recording/workers:1/real_time", 6.6, 146.0, "ms") + ", " +
                      gbench_median("BM_Reprocess_BareEstimatorInMemory/real_time", 61.0, 73.0, "ms") + "]}");
  write_text_file(raw / "chain_b5_r35.txt",
                  "measured window: triggers 525, samples 525, paired 525 -> 35 paired stereo frames/s per blade\n"
                  "whole run: triggers 615, paired 615, MISSING 0\nestimation on the same thread: 525 of 525 samples "
                  "VALID in the window\nacquisition thread: 0.01 s CPU in 3.00 s wall = 0 % of one core (24.2 us per "
                  "stereo frame)\nper blade: 0.085 % of one core\nPASSED: 35 stereo frames/s per blade, loss 0\n");
  // An earlier run in which reprocessing met its target.
  write_text_file(root_ / "earlier.json",
                  "{\"targets\": [{\"target\": \"Replay reprocessing >= 200,000 samples/s (one estimating thread per "
                  "hardware thread)\", \"status\": \"pass\", \"value\": 288.0, \"unit\": \"k samples/s\"}]}");
  const fs::path results = root_ / "certification/results/bench-2026-12-23.json";
  const auto s = rsms::test::run_process(RSMS_PYTHON, {RSMS_SUMMARIZE_PATH,
                                                       "--root",
                                                       root_.string(),
                                                       "--build-dir",
                                                       (root_ / "build").string(),
                                                       "--raw",
                                                       raw.string(),
                                                       "--results",
                                                       results.string(),
                                                       "--markdown",
                                                       (root_ / "BENCHMARKS.md").string(),
                                                       "--run-id",
                                                       "bench-2026-12-23",
                                                       "--command",
                                                       "bench/run",
                                                       "--commit",
                                                       commit_,
                                                       "--tree-modified",
                                                       "0",
                                                       "--history",
                                                       (root_ / "earlier.json").string()});
  ASSERT_EQ(s.exit_code, 0) << s.output;
  records(
      "LLR-CAM-007,reviews.md#x,pass,\"10.6 us [bench-2026-12-23#rsms_blob_extraction_bench/"
      "BM_Ours_Extract.median_us], reprocessing 148,000 samples/s [bench-2026-12-23#rsms_replay_bench/"
      "BM_Reprocess_Recording/workers:0.samples_per_s].\"\n");
  auto r = check();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string md = rsms::test::read_text_file((root_ / "BENCHMARKS.md").string());
  EXPECT_NE(md.find("git " + commit_.substr(0, 12) + ";"), std::string::npos) << md;
  EXPECT_NE(md.find("the acquisition + estimation thread only: without the DDS writes"), std::string::npos) << md;
  EXPECT_NE(md.find("| ″ | 146,000 | bare estimator, one thread, against ours on one estimating thread (thread for "
                    "thread) | 73,000 | 2.00 (2.0x slower) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("148 k samples/s; over 2 runs 148-288 k samples/s, met in 1 of 2 | short"), std::string::npos)
      << md;
}
