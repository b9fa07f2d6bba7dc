// virtual_rig.yaml on the parameter table (simulation/virtual_installation.cpp): the shipped file is the table's
// defaults, a file changes only the keys it names, every refusal names the file, key, value and bound, and the
// docs table is the code's.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "platform/config/parameter_table.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/config_files.hpp"
#include "tests/support/parameter_docs.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/text_files.hpp"

namespace {

using rsms::simulation::load_virtual_installation;
using rsms::simulation::VirtualInstallation;

std::string load_error(const std::string& name, const std::string& body) {
  return rsms::test::config_load_error("virtual-rig", name, body,
                                       [](const std::string& path) { load_virtual_installation(path); });
}

VirtualInstallation load_body(const std::string& name, const std::string& body) {
  const std::string path = rsms::test::write_config_yaml("virtual-rig", name, body);
  const VirtualInstallation rig = load_virtual_installation(path);
  std::filesystem::remove(path);
  return rig;
}

void expect_same(const VirtualInstallation& a, const VirtualInstallation& b) {
  EXPECT_EQ(a.stereo.image_width, b.stereo.image_width);
  EXPECT_EQ(a.stereo.image_height, b.stereo.image_height);
  EXPECT_EQ(a.stereo.left.K, b.stereo.left.K);
  EXPECT_EQ(a.stereo.right.K, b.stereo.right.K);
  EXPECT_EQ(a.stereo.left.D, b.stereo.left.D);
  EXPECT_EQ(a.stereo.right.D, b.stereo.right.D);
  EXPECT_EQ(a.stereo.hub_T_left.matrix(), b.stereo.hub_T_left.matrix());
  EXPECT_EQ(a.stereo.left_T_right.matrix(), b.stereo.left_T_right.matrix());
  EXPECT_EQ(a.placement.center_hub, b.placement.center_hub);
  EXPECT_EQ(a.placement.row_dir_hub, b.placement.row_dir_hub);
  EXPECT_EQ(a.placement.col_dir_hub, b.placement.col_dir_hub);
  EXPECT_EQ(a.focal_length_mm, b.focal_length_mm);
  EXPECT_EQ(a.pixel_pitch_um, b.pixel_pitch_um);
  EXPECT_EQ(a.baseline_mm, b.baseline_mm);
  EXPECT_EQ(a.standoff_mm, b.standoff_mm);
}

}  // namespace

TEST(VirtualRigConfig, TheShippedFileIsTheTablesDefaultsAndAFileChangesOnlyItsKeys) {
  RSMS_VERIFIES("LLR-CFG-004", "LLR-CFG-001");
  const VirtualInstallation shipped = load_virtual_installation(RSMS_VIRTUAL_RIG_FILE);
  // A file naming one key that holds its default value: every value the table's, bit for bit the shipped rig.
  expect_same(load_body("one-key", "baseline_mm: 200.0\n"), shipped);
  const VirtualInstallation wider = load_body("wider", "baseline_mm: 250.0\n");
  EXPECT_EQ(wider.baseline_mm, 250.0);
  EXPECT_EQ(wider.stereo.left.K, shipped.stereo.left.K);
  EXPECT_NE(wider.stereo.left_T_right.matrix(), shipped.stereo.left_T_right.matrix());
  const VirtualInstallation offset = load_body("offset", "principal_point_offset_px_left: [0, 0]\n");
  EXPECT_EQ(offset.stereo.left.K(0, 2), 0.5 * (640 - 1));
  EXPECT_EQ(offset.stereo.right.K, shipped.stereo.right.K);
}

TEST(VirtualRigConfig, EveryMistakeIsRefusedNamingTheFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-CFG-004", "LLR-SIM-001", "HLR-CFG-001");
  const auto expect_refused = [](const std::string& name, const std::string& body, const std::string& key,
                                 const std::string& what) {
    const std::string e = load_error(name, body);
    EXPECT_NE(e.find("virtual-rig-"), std::string::npos) << e;  // the file
    EXPECT_NE(e.find(": " + key + " "), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  expect_refused("unknown", "baseline: 200\n", "baseline",
                 "is not a key of the virtual rig (expected one of image_width");
  expect_refused("range", "baseline_mm: 5\n", "baseline_mm", "is out of bounds (5, expected [10, 1000] mm)");
  expect_refused("whole", "image_width: 640.5\n", "image_width",
                 "is not a whole number (640.5, expected [16, 10000] px)");
  expect_refused("short", "distortion_left: [0, 0, 0, 0]\n", "distortion_left",
                 "is not a list of 5 numbers (4 elements, expected 5 numbers in [-1, 1] -)");
  expect_refused("element", "principal_point_offset_px_right: [0, 30]\n", "principal_point_offset_px_right[1]",
                 "is out of bounds (30, expected 2 numbers in [-20, 20] px)");
  expect_refused("unit", "baseline_direction_hub: [0, 2, 0]\n", "baseline_direction_hub",
                 "is not a unit vector (norm 2, expected 1 +/- 1e-06)");
  expect_refused("crossed", "target_column_direction_hub: [-1, 0, 0]\n", "target_column_direction_hub",
                 "is not orthogonal to target_row_direction_hub (dot 1, expected |dot| <= 1e-09)");
  expect_refused("sign", "image_right_sign: 0.5\n", "image_right_sign", "is neither 1 nor -1 (0.5, expected 1 or -1)");
  expect_refused("close", "aim_point_hub_mm: [-38.1, 0, -90]\n", "aim_point_hub_mm",
                 "is closer than 50 mm to rig_centre_hub_mm (13.9 mm, expected >= 50 mm)");
  EXPECT_EQ(load_error("fine", "image_roll_deg_left: -28\n"), "");
}

TEST(VirtualRigConfig, TheDocsTableIsTheCodesTable) {
  RSMS_VERIFIES("LLR-CFG-004");
  rsms::test::expect_docs_table_is_the_codes(RSMS_SIMULATION_DOCS, "## virtual_rig.yaml keys",
                                             rsms::simulation::virtual_rig_parameters());
}
