// The Debian package on a clean Debian 12 root (issue 17 item 6): `debootstrap --variant=minbase bookworm` made once
// and cached outside the repository (/var/cache/rsms/clean-root, or $RSMS_CLEAN_ROOT_CACHE), an overlay of it per
// run, `apt-get install ./rsms_<version>_amd64.deb` in a chroot (the dependencies from the Debian mirror), then
// `rsms run` from the installed files (tests/packaging/clean_root.sh). As root, with the mirror reachable; the
// first run makes the root (minutes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;

namespace {

double epoch_s() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

// The number after `key ` in `text`, or -1.
double stamp(const std::string& text, const std::string& key) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(key + " ([0-9.]+)")) ? std::stod(m[1]) : -1.0;
}

}  // namespace

TEST(Package, InstallsWithAptOnACleanDebian12RootAndRunsFromTheInstalledFiles) {
  RSMS_VERIFIES("LLR-PKG-008", "HLR-DEP-004");
  if (geteuid() != 0) GTEST_SKIP() << "debootstrap, mount and chroot need root";
  // The delivered build is packaged, not a sanitizer or coverage build (whose package would pull in their runtimes).
  if (RSMS_INSTRUMENTED_BUILD) GTEST_SKIP() << "an instrumented build is not packaged for a clean root";
  if (!fs::exists(RSMS_DEBOOTSTRAP)) GTEST_SKIP() << "debootstrap is not installed";
  const char* env = std::getenv("RSMS_CLEAN_ROOT_CACHE");
  const std::string cache = env != nullptr && *env != '\0' ? env : "/var/cache/rsms/clean-root";
  const auto ensured = rsms::test::run_process(RSMS_CLEAN_ROOT_SCRIPT, {"ensure", cache});
  ASSERT_EQ(ensured.exit_code, 0) << ensured.output;

  const fs::path out = rsms::test::fresh_temp_dir("rsms-clean-root-");
  const auto made = rsms::test::run_process(
      RSMS_CPACK, {"-G", "DEB", "--config", std::string(RSMS_BUILD_DIR) + "/CPackConfig.cmake", "-B", out.string()});
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const fs::path deb = out / ("rsms_" RSMS_VERSION "_amd64.deb");
  ASSERT_TRUE(fs::is_regular_file(deb)) << made.output;

  const std::string domain = std::to_string(60 + (getpid() + 113) % 150);
  rsms::test::ChildProcess install(RSMS_CLEAN_ROOT_SCRIPT,
                                   {"install", cache, (out / "work").string(), deb.string(), domain});
  // The first BladeState: `rsms run` prints a revolution's line once its seven samples are estimated.
  const bool first_revolution = install.wait_for_output("\nrev ", 540.0);
  const double first_at = epoch_s();
  const auto r = install.wait(60.0);
  ASSERT_TRUE(first_revolution) << r.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\n/usr/bin/rsms\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("counters add up: yes"), std::string::npos) << r.output;
  const double start = stamp(r.output, "t_install_start");
  const double installed = stamp(r.output, "t_installed");
  ASSERT_GT(start, 0.0) << r.output;
  ASSERT_GE(installed, start) << r.output;
  std::printf(
      "clean Debian 12 root: apt-get install ./%s %.1f s; apt-get install to the first revolution of BladeState "
      "%.1f s\n",
      deb.filename().c_str(), installed - start, first_at - start);
  fs::remove_all(out);
}
