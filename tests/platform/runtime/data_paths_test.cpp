// The shipped data files' lookup (platform/runtime/data_paths.hpp): the rule on paths by hand (installed tree,
// a copy of it elsewhere, the build tree's test executables, nothing found), and on this test executable's own
// build tree.
#include "platform/runtime/data_paths.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "tests/support/requirement_tag.hpp"

namespace fs = std::filesystem;
using rsms::platform::choose_data_file;
using rsms::platform::data_file_candidates;

namespace {

// A file system of the given files only.
auto files(std::set<fs::path> present) {
  return [present = std::move(present)](const fs::path& p) { return present.contains(p); };
}

}  // namespace

TEST(DataPaths, CandidatesGoUpFromTheExecutablesFolderAndStopAtTheRoot) {
  RSMS_VERIFIES("LLR-PKG-001");
  const auto c = data_file_candidates("/opt/rsms/bin", "dds/rsms_dds_profiles.xml");
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0], fs::path("/opt/rsms/bin/share/rsms/dds/rsms_dds_profiles.xml"));
  EXPECT_EQ(c[1], fs::path("/opt/rsms/share/rsms/dds/rsms_dds_profiles.xml"));
  EXPECT_EQ(c[2], fs::path("/opt/share/rsms/dds/rsms_dds_profiles.xml"));
  EXPECT_EQ(c[3], fs::path("/share/rsms/dds/rsms_dds_profiles.xml"));
  // Deep folders: the search is bounded (kDataSearchLevels above the executable's folder), never the whole tree.
  const auto deep = data_file_candidates("/a/b/c/d/e/f/g", "x.yaml");
  ASSERT_EQ(deep.size(), static_cast<std::size_t>(rsms::platform::kDataSearchLevels + 1));
  EXPECT_EQ(deep.back(), fs::path("/a/b/c/share/rsms/x.yaml"));
}

TEST(DataPaths, TheInstalledTreeAnywhereAndTheBuildTreeFindTheirOwnCopy) {
  RSMS_VERIFIES("LLR-PKG-001");
  const fs::path rel = "simulation/fault_campaign.yaml";
  // Installed with prefix /usr, and the same tree copied to /tmp/elsewhere: each finds its own share/rsms.
  EXPECT_EQ(choose_data_file("/usr/bin", rel, files({"/usr/share/rsms/simulation/fault_campaign.yaml"})),
            fs::path("/usr/share/rsms/simulation/fault_campaign.yaml"));
  EXPECT_EQ(choose_data_file("/tmp/elsewhere/bin", rel,
                             files({"/usr/share/rsms/simulation/fault_campaign.yaml",
                                    "/tmp/elsewhere/share/rsms/simulation/fault_campaign.yaml"})),
            fs::path("/tmp/elsewhere/share/rsms/simulation/fault_campaign.yaml"));
  // The build tree: build/bin/rsms and a test executable three folders deep find build/share/rsms.
  const auto build = files({"/w/build/share/rsms/simulation/fault_campaign.yaml"});
  EXPECT_EQ(choose_data_file("/w/build/bin", rel, build),
            fs::path("/w/build/share/rsms/simulation/fault_campaign.yaml"));
  EXPECT_EQ(choose_data_file("/w/build/tests/integration/failover", rel, build),
            fs::path("/w/build/share/rsms/simulation/fault_campaign.yaml"));
  // The nearest wins: a prefix inside a prefix takes its own.
  EXPECT_EQ(choose_data_file("/p/q/bin", rel,
                             files({"/p/share/rsms/simulation/fault_campaign.yaml",
                                    "/p/q/share/rsms/simulation/fault_campaign.yaml"})),
            fs::path("/p/q/share/rsms/simulation/fault_campaign.yaml"));
}

TEST(DataPaths, NothingFoundGivesTheInstalledLayoutsPlaceSoTheReaderNamesIt) {
  RSMS_VERIFIES("LLR-PKG-001");
  EXPECT_EQ(choose_data_file("/opt/rsms/bin", "dds/rsms_dds_profiles.xml", files({})),
            fs::path("/opt/rsms/share/rsms/dds/rsms_dds_profiles.xml"));
  EXPECT_EQ(choose_data_file("/", "a.xml", files({})), fs::path("/share/rsms/a.xml"));
}

// On the real file system: this executable (build/tests/platform/runtime/) finds the build tree's staged copies
// (build/share/rsms/), which are copies, not the source files.
TEST(DataPaths, ThisTestFindsTheBuildTreesStagedCopies) {
  RSMS_VERIFIES("LLR-PKG-001");
  const fs::path exe_dir = rsms::platform::executable_directory();
  EXPECT_EQ(exe_dir, fs::canonical("/proc/self/exe").parent_path());
  const fs::path build = exe_dir.parent_path().parent_path().parent_path();
  for (const char* rel : {"dds/rsms_dds_profiles.xml", "simulation/virtual_rig.yaml", "simulation/render.yaml",
                          "simulation/fault_campaign.yaml"}) {
    const fs::path found = rsms::platform::data_file(rel);
    EXPECT_EQ(found, build / "share/rsms" / rel);
    EXPECT_TRUE(fs::is_regular_file(found)) << found;
    EXPECT_FALSE(fs::is_symlink(found)) << found;
  }
}
