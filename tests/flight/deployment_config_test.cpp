// The deployment configuration (flight): its tables are the docs', its example loads, every mistake is
// refused with the file, the key, the value and the bound, the link budget refuses a line too slow for the rate,
// and devices that do not exist or cannot be opened refuse the start (real pseudo-terminals, real files).
#include "flight/deployment_config.hpp"

#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "platform/config/config_error.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::deployment {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A folder of the test's own, with two pseudo-terminals standing for the camera adapters and one for the trigger unit
// (the slaves reached through symlinks, as a udev rule names real adapters), and readable calibration and target files.
struct Installation {
  fs::path dir;
  int masters[3] = {-1, -1, -1};
  int slaves[3] = {-1, -1, -1};
  Installation() {
    char templ[] = "/tmp/rsms-deployment-XXXXXX";
    dir = mkdtemp(templ);
    const char* names[3] = {"ttyTRIGGER", "ttyLEFT", "ttyRIGHT"};
    for (int i = 0; i < 3; ++i) {
      char name[256] = {};
      if (openpty(&masters[i], &slaves[i], name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
      fs::create_symlink(name, dir / names[i]);
    }
    std::ofstream(dir / "calib.yaml") << "%YAML:1.0\n";
    std::ofstream(dir / "target.yaml") << "%YAML:1.0\n";
  }
  ~Installation() {
    for (int i = 0; i < 3; ++i) {
      ::close(slaves[i]);
      ::close(masters[i]);
    }
    fs::remove_all(dir);
  }
  // A valid file: the trigger unit and both cameras on the ptys (relative paths: from the file's folder).
  static std::string body(const std::string& top = "", const std::string& left =
                                                           "  link: serial\n"
                                                           "      device: ttyLEFT\n") {
    return "%YAML:1.0\n---\n" + top +
           "trigger:\n  link: serial\n  device: ttyTRIGGER\n"
           "blades:\n  - blade_id: 0\n    calibration: calib.yaml\n    target: target.yaml\n    left:\n    " +
           left + "    right:\n      device: ttyRIGHT\n";
  }
  std::string write(const std::string& text, const std::string& name = "deploy.yaml") const {
    const fs::path path = dir / name;
    std::ofstream(path) << text;
    return path.string();
  }
  // The refusal of `text`, without the file's path, or "" when it loads.
  std::string error(const std::string& text, DeploymentChecks checks = {}) const {
    const std::string path = write(text);
    try {
      load_deployment(path, checks);
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.file(), path);
      std::string what = e.what();
      return what.substr(what.find(": ") + 2);
    }
    return "";
  }
};

// The rows of the docs table under `heading`: every row of the code's table, and no other.
void expect_docs_table(const std::string& docs, const std::string& heading, std::span<const config::Parameter> table) {
  const auto at = docs.find(heading);
  ASSERT_NE(at, std::string::npos) << heading;
  const std::string section = docs.substr(docs.find("| key |", at));
  const std::string rows = section.substr(0, section.find("\n\n") + 1);
  int count = 0;
  for (const auto& p : table) {
    EXPECT_NE(rows.find(config::parameter_docs_row(p) + "\n"), std::string::npos) << heading << " lacks the row\n"
                                                                                  << config::parameter_docs_row(p);
  }
  std::istringstream lines(rows);
  for (std::string line; std::getline(lines, line);)
    count += line.rfind("| key |", 0) != 0 && line.rfind("| --- |", 0) != 0;
  EXPECT_EQ(count, static_cast<int>(table.size())) << heading << ": a row for a key the code does not have";
}

TEST(DeploymentConfig, TheDocsTablesAreTheCodesTables) {
  RSMS_VERIFIES("LLR-DEP-003", "LLR-CFG-001");
  const std::string docs = read_text(RSMS_DEPLOYMENT_DOCS);
  ASSERT_FALSE(docs.empty()) << RSMS_DEPLOYMENT_DOCS;
  expect_docs_table(docs, "### Top-level keys", deployment_parameters());
  expect_docs_table(docs, "### A link", link_parameters());
  expect_docs_table(docs, "### A blade", blade_parameters());
}

TEST(DeploymentConfig, TheExampleLoads) {
  RSMS_VERIFIES("LLR-DEP-003", "LLR-DEP-007", "HLR-DEP-001");
  const std::string docs = read_text(RSMS_DEPLOYMENT_DOCS);
  const auto begin = docs.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const std::string example = docs.substr(begin + 8, docs.find("```", begin + 8) - begin - 8);
  Installation inst;
  const std::string path = inst.write(example);
  const DeploymentConfig c = load_deployment(path, {.files = false, .devices = false});
  EXPECT_EQ(c.role, Role::all);
  EXPECT_EQ(c.triggers_per_rev, 7);
  EXPECT_EQ(c.max_rpm, 320.0);
  EXPECT_EQ(c.blobs_per_frame, 8);
  EXPECT_EQ(c.dds.profile, "deployment");
  EXPECT_EQ(c.dds.interfaces, std::vector<std::string>{"10.61.0.2"});
  EXPECT_EQ(c.dds.partition, "rsms");
  EXPECT_EQ(c.trigger.kind, LinkKind::serial);
  EXPECT_EQ(c.trigger.device, "/dev/ttyS3");
  EXPECT_EQ(c.trigger.baud, 115200u);
  ASSERT_EQ(c.blades.size(), 1u);
  EXPECT_EQ(c.blades[0].calibration, (inst.dir / "blade0-calib.yaml").string());  // from the file's folder
  EXPECT_EQ(c.blades[0].left.device, "/dev/ttyUSB0");
  EXPECT_EQ(c.blades[0].right.device, "/dev/ttyUSB1");
  EXPECT_EQ(c.health.get("window_s"), 1.0);
  EXPECT_EQ(c.health.get("frame_timeout_s"), 0.043);
  EXPECT_NEAR(c.max_trigger_rate_hz(), 320.0 / 60.0 * 7.0, 1e-12);
  // The same file with its checks: the calibration file is not there, then (once it is) a device is refused.
  EXPECT_EQ(inst.error(example, {.files = true, .devices = false}).rfind("blades[0].calibration cannot be read", 0),
            0u);
  std::ofstream(inst.dir / "blade0-calib.yaml") << "%YAML:1.0\n";
  std::ofstream(inst.dir / "blade0-target.yaml") << "%YAML:1.0\n";
  EXPECT_EQ(inst.error(example, {.files = true, .devices = false}), "");
  const std::string refused = inst.error(example);  // /dev/ttyS3 may exist here; /dev/ttyUSB0 and 1 hardly both
  EXPECT_NE(refused.find(".device cannot be opened"), std::string::npos) << refused;
}

TEST(DeploymentConfig, DefaultsComeFromTheTablesAndTheDevicesOpen) {
  RSMS_VERIFIES("LLR-DEP-003", "LLR-DEP-006", "LLR-DEP-007", "HLR-DEP-001");
  Installation inst;
  const DeploymentConfig c = load_deployment(inst.write(Installation::body()));
  for (const auto& p : deployment_parameters()) {
    EXPECT_LE(p.min, p.default_value) << p.key;
    EXPECT_LE(p.default_value, p.max) << p.key;
    EXPECT_FALSE(p.description.empty()) << p.key;
  }
  EXPECT_EQ(c.role, Role::all);
  EXPECT_EQ(c.triggers_per_rev, 7);
  EXPECT_EQ(c.max_rpm, 300.0);
  EXPECT_EQ(c.blobs_per_frame, 8);
  EXPECT_EQ(c.max_link_load_fraction, 1.0);
  EXPECT_EQ(c.dds.profile, "loopback");
  EXPECT_TRUE(c.dds.interfaces.empty());
  EXPECT_EQ(c.dds.domain, 0);
  EXPECT_EQ(c.blades[0].right.kind, LinkKind::serial);  // `link` not written: the table's default
  EXPECT_EQ(c.blades[0].right.baud, 115200u);
  EXPECT_EQ(c.blades[0].left.device, (inst.dir / "ttyLEFT").string());
  for (const auto& p : health::health_parameters()) EXPECT_EQ(c.health.get(p.key), p.default_value) << p.key;
  const std::string text = describe(c);
  EXPECT_NE(text.find("trigger          serial " + (inst.dir / "ttyTRIGGER").string() +
                      " 115200 baud 8N1: "
                      "25-byte frames x 10 bits x 35 Hz = 8750 bit/s, 7.6 % of the line"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("61-byte frames x 10 bits x 35 Hz = 21350 bit/s, 18.5 % of the line (full at 188.9 Hz)"),
            std::string::npos)
      << text;
}

TEST(DeploymentConfig, EveryMistakeIsRefusedNamingTheFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-DEP-004", "LLR-DEP-008", "HLR-DEP-001", "HLR-CFG-001");
  Installation inst;
  const auto error = [&](const std::string& text) { return inst.error(text, {.files = false, .devices = false}); };
  EXPECT_EQ(error(Installation::body("rol: all\n")),
            "rol is not a deployment key (expected one of role, triggers_per_rev, max_rpm, blobs_per_frame, "
            "max_link_load_fraction, dds_profile, dds_interfaces, dds_domain, dds_partition, trigger, blades, health)");
  EXPECT_EQ(error(Installation::body("role: pilot\n")),
            "role is not one of its words (pilot, expected all, acquisition, estimation_primary, estimation_backup "
            "or health)");
  EXPECT_EQ(error(Installation::body("blobs_per_frame: 33\n")),
            "blobs_per_frame is out of bounds (33, expected [1, 32] blobs)");
  EXPECT_EQ(error(Installation::body("dds_interfaces: 10.61.0.2, eth0\n")),
            "dds_interfaces is not a list of IPv4 addresses (eth0, expected dotted quads, comma-separated)");
  EXPECT_EQ(error(Installation::body("", "  link: serial\n      baud: 115000\n      device: ttyLEFT\n")),
            "blades[0].left.baud is not a standard baud rate (115000, expected one of 1200, 1800, 2400, 4800, 9600, "
            "19200, 38400, 57600, 115200, 230400, 460800, 500000, 576000, 921600, 1000000, 1152000, 1500000, "
            "2000000, 2500000, 3000000, 3500000, 4000000)");
  EXPECT_EQ(error(Installation::body("", "  link: serial\n")),
            "blades[0].left.device is missing (expected the tty of a serial link)");
  EXPECT_EQ(error(Installation::body("", "  link: serial\n      device: ttyLEFT\n      port: 5000\n")),
            "blades[0].left.port is not a key of a serial link (5000, expected link, device, baud)");
  EXPECT_EQ(error(Installation::body("", "  link: udp\n      bind_address: 127.0.0.1\n")),
            "blades[0].left.port is missing (expected 1 to 65535)");
  EXPECT_EQ(error(Installation::body("", "  link: udp\n      port: 5000\n      bind_address: localhost\n")),
            "blades[0].left.bind_address is not an IPv4 address (localhost, expected a dotted quad such as 10.61.0.2)");
  EXPECT_EQ(error(Installation::body("", "  link: udp\n      port: 5000\n      device: ttyLEFT\n")),
            "blades[0].left.device is not a key of a udp link (ttyLEFT, expected link, bind_address, port, peer)");
  EXPECT_EQ(error(Installation::body("", "  link: serial\n      device: ttyRIGHT\n")),
            "blades[0].right.device is used by two links (" + (inst.dir / "ttyRIGHT").string() +
                ", expected not the same as blades[0].left)");
  EXPECT_EQ(error(Installation::body("", "  link: udp\n      port: 5000\n")),
            "blades[0].right.link differs from blades[0].left.link (serial, expected udp: the acquisition reads a "
            "blade's two cameras on one kind of link)");
  EXPECT_EQ(error(Installation::body("", "  link: serial\n      device: ttyLEFT\n      baud: 230400\n")),
            "blades[0].right.baud differs from blades[0].left.baud (115200, expected 230400: the acquisition reads a "
            "blade's two cameras at one baud rate)");
  EXPECT_EQ(error(Installation::body("", "  linc: serial\n")),
            "blades[0].left.linc is not a link key (expected one of link, device, baud, bind_address, port, peer)");
  EXPECT_EQ(error("%YAML:1.0\ntrigger:\n  device: ttyTRIGGER\n"),
            "blades is missing (expected 1 to 8 maps of keys, one per item)");
  EXPECT_EQ(error("%YAML:1.0\nblades: []\n"), "trigger is missing (expected a map of keys)");
  const std::string two_blades = Installation::body() +
                                 "  - blade_id: 0\n    calibration: calib.yaml\n    target: target.yaml\n"
                                 "    left:\n      link: udp\n      port: 5001\n    right:\n      link: udp\n"
                                 "      port: 5002\n";
  EXPECT_EQ(error(two_blades), "blades[1].blade_id is used twice (0, expected not the id of blades[0])");
  EXPECT_EQ(error("%YAML:1.0\ntrigger:\n  device: ttyTRIGGER\nblades:\n  - blade_id: 0\n    target: t.yaml\n"),
            "blades[0].calibration is missing (expected the blade's calibration file)");
  // The health section is health's own table (health/health_config.hpp), named by its path in the file.
  EXPECT_EQ(error(Installation::body("health:\n  windw_s: 1\n")).rfind("health.windw_s is not a health parameter", 0),
            0u);
  EXPECT_EQ(error(Installation::body("health:\n  window_s: 100\n")),
            "health.window_s is out of bounds (100, expected [0.1, 60] s)");
  EXPECT_EQ(error(Installation::body("health:\n  loss_degraded_fraction: 0.6\n  loss_failed_fraction: 0.4\n")),
            "health.loss_degraded_fraction is above health.loss_failed_fraction (0.6, expected <= 0.4)");
  EXPECT_EQ(error(Installation::body()), "");
}

TEST(DeploymentConfig, AFastRotorOnA115200BaudCameraLinkIsRefusedWithTheNumbers) {
  RSMS_VERIFIES("LLR-DEP-005", "HLR-DEP-001");
  Installation inst;
  const DeploymentChecks none{.files = false, .devices = false};
  // RSF's rate (ARCHITECTURE §6: 263 Hz, about 61 per revolution): 61-byte frames need ~160 kbit/s.
  EXPECT_EQ(inst.error(Installation::body("triggers_per_rev: 61\nmax_rpm: 258.7\n"), none),
            "blades[0].left.baud cannot carry the link budget (115200, expected at least 160438 baud: 61-byte frames x "
            "10 bits x 263 Hz = 160438 bit/s at 61/rev and 258.7 rpm)");
  // The same rate on 230400-baud camera links loads; the trigger unit's 25-byte reports fit 115200.
  const std::string fast = "  link: serial\n      device: ttyLEFT\n      baud: 230400\n";
  const std::string both_fast = Installation::body("triggers_per_rev: 61\nmax_rpm: 258.7\n", fast);
  EXPECT_EQ(
      inst.error(both_fast.substr(0, both_fast.rfind("device: ttyRIGHT")) + "device: ttyRIGHT\n      baud: 230400\n",
                 none),
      "");
  // A margin asked for is kept: the paper's 35 Hz takes 18.5 % of a 115200 line, more than 10 %.
  EXPECT_EQ(inst.error(Installation::body("max_link_load_fraction: 0.1\n"), none),
            "blades[0].left.baud cannot carry the link budget (115200, expected at least 213500 baud: 61-byte frames x "
            "10 bits x 35 Hz = 21350 bit/s at 7/rev and 300 rpm, at most 0.1 of the line)");
  // 32-blob frames (205 bytes) saturate 115200 baud at 56.2 Hz: 7/rev at 500 rpm (58.3 Hz) is refused.
  EXPECT_NE(inst.error(Installation::body("blobs_per_frame: 32\nmax_rpm: 500\n"), none).find("205-byte frames"),
            std::string::npos);
  EXPECT_EQ(inst.error(Installation::body("blobs_per_frame: 32\nmax_rpm: 480\n"), none), "");  // 56.0 Hz
}

TEST(DeploymentConfig, DevicesThatDoNotExistOrCannotBeOpenedRefuseTheStart) {
  RSMS_VERIFIES("LLR-DEP-006", "HLR-DEP-001");
  Installation inst;
  EXPECT_EQ(inst.error(Installation::body()), "");  // the three ptys open
  const std::string missing = Installation::body("", "  link: serial\n      device: ttyNOWHERE\n");
  EXPECT_EQ(inst.error(missing), "blades[0].left.device cannot be opened (" + (inst.dir / "ttyNOWHERE").string() +
                                     ": No such file or directory, expected a terminal this process may read and "
                                     "write)");
  std::ofstream(inst.dir / "not-a-tty") << "bytes";
  EXPECT_EQ(inst.error(Installation::body("", "  link: serial\n      device: not-a-tty\n")),
            "blades[0].left.device cannot be opened (" + (inst.dir / "not-a-tty").string() +
                ": is not a terminal, expected a terminal this process may read and write)");
  // A pty whose master side is gone cannot be opened (EIO), as an unplugged USB adapter's node is gone.
  ::close(inst.masters[0]);
  inst.masters[0] = -1;
  EXPECT_EQ(inst.error(Installation::body()).rfind("trigger.device cannot be opened", 0), 0u);
  // A role that opens no link does not need the devices (one process per role, ARCHITECTURE §9).
  EXPECT_EQ(inst.error(Installation::body("role: estimation_backup\n", "  link: serial\n      device: ttyNOWHERE\n")),
            "");
  EXPECT_EQ(inst.error(Installation::body("role: acquisition\n")).rfind("trigger.device cannot be opened", 0), 0u);
  // The calibration and target files must be readable.
  fs::remove(inst.dir / "target.yaml");
  EXPECT_EQ(inst.error(Installation::body("role: health\n")),
            "blades[0].target cannot be read (" + (inst.dir / "target.yaml").string() +
                ": No such file or directory, expected a readable target file)");
}

}  // namespace
}  // namespace rsms::deployment
