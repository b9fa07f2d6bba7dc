// rsms-flight (flight/rsms_flight_main.cpp): the flight executable holds no ground code, and
// --check-config loads a deployment file with every check and prints the verdict. The executable is run for real.
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

namespace fs = std::filesystem;

// The namespaces of ground code (tools/, simulation/) and the firmware models of the camera, which run in the ground
// emulator, never on the flight computer.
constexpr std::array<std::string_view, 10> kGroundNamespaces{
    "rsms::simulation::",  "rsms::recording::", "rsms::cli::", "rsms::view::",   "rsms::tools::",
    "rsms::calibration::", "rsms::campaign::",  "rsms::pai::", "rsms::netlab::", "rsms::smart_camera::"};
// Shared libraries only ground code needs: image files and windows (renderer, calibration views), SQLite
// (recording), the ground tool's option parser.
constexpr std::array<std::string_view, 5> kGroundLibraries{
    "libopencv_imgcodecs", "libopencv_highgui", "libopencv_videoio", "libsqlite3", "libboost_program_options"};

// The lines of `nm -C --defined-only` output that define a ground symbol.
std::vector<std::string> ground_symbols(const std::string& nm_output) {
  std::vector<std::string> found;
  std::istringstream lines(nm_output);
  for (std::string line; std::getline(lines, line);) {
    for (std::string_view ns : kGroundNamespaces) {
      if (line.find(ns) != std::string::npos) {
        found.push_back(line);
        break;
      }
    }
  }
  return found;
}

// The NEEDED entries of `readelf -d` output that name a ground library.
std::vector<std::string> ground_libraries(const std::string& readelf_output) {
  std::vector<std::string> found;
  std::istringstream lines(readelf_output);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("(NEEDED)") == std::string::npos) continue;
    for (std::string_view lib : kGroundLibraries) {
      if (line.find(lib) != std::string::npos) found.push_back(line);
    }
  }
  return found;
}

TEST(FlightExecutable, LinksNoGroundCode) {
  RSMS_VERIFIES("LLR-DEP-020", "HLR-DEP-003");
  // The check itself finds what it looks for (a ground tool's symbols and libraries would fail it).
  EXPECT_EQ(ground_symbols("0000000000401000 T rsms::simulation::RotorModel::step(double)\n"
                           "0000000000401100 T rsms::deployment::load_deployment(std::string const&)\n")
                .size(),
            1u);
  EXPECT_EQ(ground_libraries(" 0x0000000000000001 (NEEDED)  Shared library: [libsqlite3.so.0]\n").size(), 1u);

  const auto nm = rsms::test::run_process("/usr/bin/nm", {"-C", "--defined-only", RSMS_FLIGHT_PATH});
  ASSERT_EQ(nm.exit_code, 0) << nm.output;
  ASSERT_NE(nm.output.find("rsms::deployment::load_deployment"), std::string::npos);  // it is the right binary
  const auto symbols = ground_symbols(nm.output);
  EXPECT_TRUE(symbols.empty()) << symbols.size() << " ground symbols in rsms-flight, the first: " << symbols.front();
  const auto readelf = rsms::test::run_process("/usr/bin/readelf", {"-d", RSMS_FLIGHT_PATH});
  ASSERT_EQ(readelf.exit_code, 0) << readelf.output;
  ASSERT_NE(readelf.output.find("(NEEDED)"), std::string::npos);
  const auto libraries = ground_libraries(readelf.output);
  EXPECT_TRUE(libraries.empty()) << "rsms-flight needs a ground library: " << libraries.front();
}

TEST(FlightExecutable, CheckConfigLoadsTheDeploymentFileAndPrintsTheVerdict) {
  RSMS_VERIFIES("LLR-DEP-021", "HLR-DEP-003", "HLR-DEP-001");
  char templ[] = "/tmp/rsms-flight-XXXXXX";
  const fs::path dir = mkdtemp(templ);
  int masters[3], slaves[3];
  const char* names[3] = {"ttyTRIGGER", "ttyLEFT", "ttyRIGHT"};
  for (int i = 0; i < 3; ++i) {
    char name[256] = {};
    ASSERT_EQ(openpty(&masters[i], &slaves[i], name, nullptr, nullptr), 0);
    fs::create_symlink(name, dir / names[i]);
  }
  std::ofstream(dir / "calib.yaml") << "%YAML:1.0\n";
  std::ofstream(dir / "target.yaml") << "%YAML:1.0\n";
  const std::string good =
      "%YAML:1.0\n---\nrole: acquisition\ntrigger:\n  device: ttyTRIGGER\nblades:\n"
      "  - blade_id: 0\n    calibration: calib.yaml\n    target: target.yaml\n"
      "    left:\n      device: ttyLEFT\n    right:\n      device: ttyRIGHT\n";
  std::ofstream(dir / "deploy.yaml") << good;
  const std::string path = (dir / "deploy.yaml").string();
  const auto ok = rsms::test::run_process(RSMS_FLIGHT_PATH, {"--check-config", "--config", path});
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("rsms-flight: " + path + ": configuration OK"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("role acquisition, 7/rev up to 300 rpm (35 Hz)"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("blades[0].left"), std::string::npos) << ok.output;

  // A camera link too slow for the rate refuses, naming the file, the key, the value and the bound.
  std::ofstream(dir / "fast.yaml") << good << "triggers_per_rev: 61\nmax_rpm: 258.7\n";
  const auto refused =
      rsms::test::run_process(RSMS_FLIGHT_PATH, {"--config", (dir / "fast.yaml").string(), "--check-config"});
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_NE(refused.output.find("configuration refused: " + (dir / "fast.yaml").string() +
                                ": blades[0].left.baud cannot carry the link budget (115200, expected at least 160438"),
            std::string::npos)
      << refused.output;
  // An unplugged adapter refuses the start.
  ::close(masters[1]);
  const auto unplugged = rsms::test::run_process(RSMS_FLIGHT_PATH, {"--check-config", "--config", path});
  EXPECT_EQ(unplugged.exit_code, 1) << unplugged.output;
  EXPECT_NE(unplugged.output.find("blades[0].left.device cannot be opened"), std::string::npos) << unplugged.output;
  // Without --check-config it does not pretend to run what this build cannot run yet.
  const auto run = rsms::test::run_process(RSMS_FLIGHT_PATH, {"--config", (dir / "fast.yaml").string()});
  EXPECT_EQ(run.exit_code, 1) << run.output;  // the refusal comes first
  EXPECT_EQ(rsms::test::run_process(RSMS_FLIGHT_PATH, {"--check-config"}).exit_code, 2);
  EXPECT_EQ(rsms::test::run_process(RSMS_FLIGHT_PATH, {"--config"}).exit_code, 2);
  for (int i = 0; i < 3; ++i) {
    ::close(slaves[i]);
    if (i != 1) ::close(masters[i]);
  }
  fs::remove_all(dir);
}

}  // namespace
