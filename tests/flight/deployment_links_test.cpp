// What a deployment file gives each component's configuration (flight/deployment_links.hpp): the values
// of the file, value for value, and the component's own defaults for everything else.
#include "flight/deployment_links.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "platform/config/config_error.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::deployment {
namespace {

namespace fs = std::filesystem;

struct TempFile {
  fs::path path = fs::temp_directory_path() / ("rsms-deployment-links-" + std::to_string(getpid()) + ".yaml");
  explicit TempFile(const std::string& text) { std::ofstream(path) << text; }
  ~TempFile() { fs::remove(path); }
};

constexpr const char* kTwoBlades =
    "%YAML:1.0\n---\ntriggers_per_rev: 9\ndds_profile: deployment\ndds_interfaces: 10.61.0.2,10.62.0.2\n"
    "dds_domain: 7\ndds_partition: rig-3\n"
    "trigger:\n  link: udp\n  bind_address: 127.0.0.1\n  port: 5100\n  peer: 127.0.0.9\n"
    "blades:\n"
    "  - blade_id: 2\n    calibration: /c2.yaml\n    target: /t2.yaml\n"
    "    left:\n      device: /dev/ttyRS422-0\n      baud: 460800\n"
    "    right:\n      device: /dev/ttyRS422-1\n      baud: 460800\n"
    "  - blade_id: 4\n    calibration: /c4.yaml\n    target: /t4.yaml\n"
    "    left:\n      link: udp\n      port: 5001\n"
    "    right:\n      link: udp\n      bind_address: 127.0.0.2\n      port: 5002\n";

TEST(DeploymentLinks, EachComponentGetsTheFilesValuesAndItsOwnDefaultsForTheRest) {
  RSMS_VERIFIES("LLR-DEP-008", "HLR-DEP-001");
  const TempFile file(kTwoBlades);
  const DeploymentConfig c = load_deployment(file.path.string(), {.files = false, .devices = false});
  const acquisition::AcquisitionConfig defaults;

  const acquisition::AcquisitionConfig serial = acquisition_config(c, 0);
  EXPECT_EQ(serial.link, acquisition::CameraLinkKind::kSerial);
  EXPECT_EQ(serial.serial_devices[0], "/dev/ttyRS422-0");
  EXPECT_EQ(serial.serial_devices[1], "/dev/ttyRS422-1");
  EXPECT_EQ(serial.baud_rate, 460800u);
  EXPECT_EQ(serial.trigger_source, acquisition::TriggerSource::kExternal);  // the trigger unit fires them
  EXPECT_EQ(serial.trigger.triggers_per_rev, 9);
  EXPECT_EQ(serial.assembler.triggers_per_rev, 9);
  EXPECT_EQ(serial.assembler.blade_id, 2);
  EXPECT_EQ(serial.assembler.timeout, defaults.assembler.timeout);  // not in the file: the component's default
  EXPECT_EQ(serial.idle_flush, defaults.idle_flush);
  EXPECT_EQ(acquisition::validate(serial), "");  // a file that loads maps to a configuration the component takes

  const acquisition::AcquisitionConfig udp = acquisition_config(c, 1);
  EXPECT_EQ(udp.link, acquisition::CameraLinkKind::kUdp);
  EXPECT_EQ(udp.udp[0].bind_address, "127.0.0.1");  // the table's default
  EXPECT_EQ(udp.udp[0].port, 5001);
  EXPECT_EQ(udp.udp[1].bind_address, "127.0.0.2");
  EXPECT_EQ(udp.udp[1].port, 5002);
  EXPECT_EQ(udp.assembler.blade_id, 4);
  EXPECT_EQ(udp.baud_rate, defaults.baud_rate);  // a UDP pair has no baud rate: the component's own, unused
  EXPECT_EQ(acquisition::validate(udp), "");
  EXPECT_THROW(acquisition_config(c, 2), std::out_of_range);

  const acquisition::TriggerLinkConfig trigger = trigger_link_config(c);
  EXPECT_EQ(trigger.kind, acquisition::TriggerLinkKind::kUdp);
  EXPECT_EQ(trigger.udp.bind_address, "127.0.0.1");
  EXPECT_EQ(trigger.udp.port, 5100);
  EXPECT_EQ(trigger.udp_peer, "127.0.0.9");
  EXPECT_EQ(trigger.serial.baud_rate, acquisition::TriggerLinkConfig{}.serial.baud_rate);

  const dds::ParticipantOptions dds = participant_options(c, "rsms-flight");
  EXPECT_EQ(dds.profile, "deployment");
  EXPECT_EQ(dds.interfaces, (std::vector<std::string>{"10.61.0.2", "10.62.0.2"}));
  EXPECT_EQ(dds.domain_id, 7);
  EXPECT_EQ(dds.partition, "rig-3");
  EXPECT_EQ(dds.name, "rsms-flight");
}

TEST(DeploymentLinks, APeerOnACameraLinkIsRefusedBecauseNothingWouldEnforceIt) {
  RSMS_VERIFIES("LLR-DEP-008", "HLR-CFG-001");
  std::string text = kTwoBlades;
  text.replace(text.find("      port: 5001\n"), 17, "      port: 5001\n      peer: 10.61.0.21\n");
  const TempFile file(text);
  try {
    load_deployment(file.path.string(), {.files = false, .devices = false});
    ADD_FAILURE() << "a camera link's peer was taken";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), file.path.string() +
                                         ": blades[1].left.peer is not enforced on a camera link yet (10.61.0.21, "
                                         "expected empty (only the trigger link filters its sender))");
  }
}

}  // namespace
}  // namespace rsms::deployment
