// The layering rule (ARCHITECTURE §3: airborne code never includes or links ground code), checked by machine on
// the real tree and shown to fail on small trees that break it: an include (certification/tools/check_layering.py)
// and a link (cmake/RsmsLayering.cmake, which fails the configuration).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;
using rsms::test::run_process;
using rsms::test::write_text_file;

TEST(Layering, TheProjectsAirborneSourcesIncludeNoGroundHeader) {
  RSMS_VERIFIES("LLR-BLD-009");
  const auto r = run_process(RSMS_PYTHON, {RSMS_LAYERING_CHECKER, "--root", RSMS_SOURCE_ROOT});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("layering: 0 violation(s)"), std::string::npos) << r.output;
}

TEST(Layering, AGroundIncludeInAirborneCodeIsNamedWithItsFileAndLine) {
  RSMS_VERIFIES("LLR-BLD-009");
  const fs::path root = rsms::test::fresh_temp_dir("rsms-layering-");
  write_text_file(root / "components/x/solver.cpp",
                  "#include \"components/x/solver.hpp\"\n#include \"simulation/rotor_model.hpp\"\n");
  write_text_file(root / "health/monitor.hpp", "#pragma once\n  #  include <tests/support/clock.hpp>\n");
  write_text_file(root / "platform/ok.cpp", "#include \"platform/ok.hpp\"\n#include <vector>\n");
  write_text_file(root / "tools/cli.cpp", "#include \"components/x/solver.hpp\"\n");  // ground may use airborne
  const auto r = run_process(RSMS_PYTHON, {RSMS_LAYERING_CHECKER, "--root", root.string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("components/x/solver.cpp:2: airborne code includes ground header simulation/rotor_model.hpp"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("health/monitor.hpp:2: airborne code includes ground header tests/support/clock.hpp"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("platform/ok.cpp"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("tools/cli.cpp"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("layering: 2 violation(s)"), std::string::npos) << r.output;
  fs::remove_all(root);
}

// Arrows point down only: tools -> simulation -> flight -> components/health -> platform -> idl. The deployment
// configuration, first written in platform/, included the acquisition component: that is the case shown here.
TEST(Layering, AnIncludeThatPointsUpALayerIsNamedWithItsFileAndLine) {
  RSMS_VERIFIES("LLR-BLD-009");
  const fs::path root = rsms::test::fresh_temp_dir("rsms-layering-up-");
  write_text_file(root / "platform/deployment/links.hpp",
                  "#pragma once\n#include \"platform/config/table.hpp\"\n#include \"components/acquisition/frame.hpp\"\n");
  write_text_file(root / "components/acquisition/frame.hpp", "#pragma once\n#include \"flight/deployment.hpp\"\n");
  write_text_file(root / "idl/wire.idl", "#include \"platform/dds/x.idl\"\n");
  // Down, or within a layer: allowed.
  write_text_file(root / "health/reader.hpp", "#include \"components/acquisition/frame.hpp\"\n#include \"idl/wire.hpp\"\n");
  write_text_file(root / "flight/deployment.hpp", "#include \"health/reader.hpp\"\n#include \"platform/x.hpp\"\n");
  write_text_file(root / "simulation/rig.cpp", "#include \"flight/deployment.hpp\"\n");
  write_text_file(root / "tools/cli.cpp", "#include \"simulation/rig.hpp\"\n");
  write_text_file(root / "tests/t.cpp", "#include \"tools/cli.hpp\"\n");
  const auto r = run_process(RSMS_PYTHON, {RSMS_LAYERING_CHECKER, "--root", root.string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("platform/deployment/links.hpp:3: platform/ includes components/acquisition/frame.hpp of a "
                          "higher layer"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("components/acquisition/frame.hpp:2: components/ includes flight/deployment.hpp of a higher "
                          "layer"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("idl/wire.idl:1: idl/ includes platform/dds/x.idl of a higher layer"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("tools -> simulation -> flight -> components/health -> platform -> idl"), std::string::npos)
      << r.output;
  for (const char* allowed : {"health/reader.hpp", "flight/deployment.hpp:", "simulation/rig.cpp", "tools/cli.cpp",
                              "tests/t.cpp"})
    EXPECT_EQ(r.output.find(allowed), std::string::npos) << allowed << ": " << r.output;
  EXPECT_NE(r.output.find("layering: 3 violation(s)"), std::string::npos) << r.output;
  fs::remove_all(root);
}

// A project of three interface libraries laid out like ours: components/x links platform, which links tools when
// `platform_links_ground`. The configuration must fail naming both airborne targets (the second one through
// the first), and pass when the link is not there.
TEST(Layering, AnAirborneTargetLinkingAGroundTargetFailsTheConfiguration) {
  RSMS_VERIFIES("LLR-BLD-009");
  for (const bool platform_links_ground : {true, false}) {
    const fs::path root = rsms::test::fresh_temp_dir("rsms-layering-cmake-");
    write_text_file(root / "CMakeLists.txt",
                    "cmake_minimum_required(VERSION 3.25)\nproject(probe NONE)\n"
                    "add_subdirectory(tools)\nadd_subdirectory(platform)\nadd_subdirectory(components)\n"
                    "include(" RSMS_LAYERING_CMAKE
                    ")\n"
                    "rsms_check_layering(AIRBORNE components platform health idl GROUND tools simulation bench "
                    "tests fuzz)\n");
    write_text_file(root / "tools/CMakeLists.txt", "add_library(ground_lib INTERFACE)\n");
    write_text_file(root / "platform/CMakeLists.txt",
                    std::string("add_library(platform_lib INTERFACE)\n") +
                        (platform_links_ground ? "target_link_libraries(platform_lib INTERFACE ground_lib)\n" : ""));
    write_text_file(root / "components/CMakeLists.txt", "add_subdirectory(x)\n");
    write_text_file(root / "components/x/CMakeLists.txt",
                    "add_library(air_lib INTERFACE)\ntarget_link_libraries(air_lib INTERFACE platform_lib)\n");
    const auto r = run_process(RSMS_CMAKE, {"-S", root.string(), "-B", (root / "build").string()});
    if (platform_links_ground) {
      EXPECT_NE(r.exit_code, 0) << r.output;
      EXPECT_NE(r.output.find("platform_lib (platform/, airborne) links ground_lib (tools/, ground)"),
                std::string::npos)
          << r.output;
      EXPECT_NE(r.output.find("air_lib (components/, airborne) links ground_lib (tools/, ground)"), std::string::npos)
          << r.output;
    } else {
      EXPECT_EQ(r.exit_code, 0) << r.output;
    }
    fs::remove_all(root);
  }
}
