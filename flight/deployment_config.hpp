#pragma once
// The deployment configuration: one file per computer naming what that computer's airborne processes run on
// (issue 17 item 1, docs/README.md): per blade the two camera links (a serial tty and its baud rate, or a UDP
// endpoint) and the calibration and target files; the trigger-unit link; the DDS profile, interfaces, domain,
// partition and role; and the health keys (health's own table, in a `health:` section).
//
// Every key is declared once, in the parameter tables below (platform/config); the docs table is tested equal to
// them. load_deployment() checks everything before anything starts and refuses with the file, the key (by its path
// in the file, "blades[0].left.baud"), the value and the bound (HLR-CFG-001, HLR-DEP-001):
//   - every key against its table; keys of the other kind of link on a link (`port` on a serial link);
//   - what a link needs (a serial link's device and a standard baud rate; a UDP link's port and IPv4 addresses);
//   - no device, and no UDP address and port, used twice; blade ids unique;
//   - the link budget (link_budget.hpp) of every serial link at the highest trigger rate (max_rpm x N / 60);
//   - the calibration and target files can be read, and (for a role that opens them) every serial device exists,
//     is a terminal and can be opened for reading and writing.
// Relative paths (devices, calibration and target files) are taken from the deployment file's folder.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "health/health_config.hpp"
#include "platform/config/parameter_table.hpp"

namespace rsms::deployment {

// What the processes of this computer run (ARCHITECTURE §4, §9): the whole chain in one process, or one role.
enum class Role { all, acquisition, estimation_primary, estimation_backup, health };
std::string_view to_string(Role role) noexcept;
// True for the roles that open the camera and trigger links (all, acquisition).
bool opens_devices(Role role) noexcept;

enum class LinkKind { serial, udp };

// One link: a camera's or the trigger unit's.
struct LinkSettings {
  std::string name;  // its path in the file: "trigger", "blades[0].left"
  LinkKind kind{};
  std::string device;        // serial: the tty, made absolute
  unsigned baud{};           // serial
  std::string bind_address;  // udp: the local IPv4 address
  unsigned short port{};     // udp: the local port
  std::string peer;          // udp: the sender's IPv4 address; empty: any
};

struct BladeSettings {
  int blade_id{};
  std::string calibration;  // made absolute
  std::string target;
  LinkSettings left;
  LinkSettings right;
};

struct DdsSettings {
  std::string profile;                  // loopback or deployment (platform/dds)
  std::vector<std::string> interfaces;  // IPv4 addresses; empty: the profile's own
  int domain{};
  std::string partition;  // empty: the default partition
};

// A loaded, checked deployment file. The values come from the tables (the field initialisers are not defaults).
struct DeploymentConfig {
  std::string path;
  Role role{};
  int triggers_per_rev{};
  double max_rpm{};
  int blobs_per_frame{};
  double max_link_load_fraction{};
  DdsSettings dds;
  LinkSettings trigger;
  std::vector<BladeSettings> blades;
  health::HealthConfig health;
  // The highest trigger rate: max_rpm / 60 x triggers_per_rev, Hz.
  double max_trigger_rate_hz() const noexcept;
};

// The tables: the file's top-level keys; a link's keys (trigger, blades[].left, blades[].right); a blade's keys.
std::span<const config::Parameter> deployment_parameters();
std::span<const config::Parameter> link_parameters();
std::span<const config::Parameter> blade_parameters();

inline constexpr std::size_t kMaxBlades = 8;

// What load_deployment() checks beyond the file itself (both on: what the flight executable does).
struct DeploymentChecks {
  bool files = true;    // the calibration and target files can be read
  bool devices = true;  // serial devices exist, are terminals and open (for a role that opens them)
};

// Reads and checks `path`. Throws config::ConfigError naming the file, the key, the value and the bound.
DeploymentConfig load_deployment(const std::string& path, DeploymentChecks checks = {});

// A few lines for --check-config: role, each link with its load, the DDS settings.
std::string describe(const DeploymentConfig& config);

}  // namespace rsms::deployment
