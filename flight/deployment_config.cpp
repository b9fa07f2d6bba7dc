#include "flight/deployment_config.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <utility>

#include "flight/device_access.hpp"
#include "flight/link_budget.hpp"
#include "platform/config/config_error.hpp"
#include "platform/config/parameter_sections.hpp"
#include "platform/config/yaml_file.hpp"
#include "platform/dds/participant.hpp"

namespace rsms::deployment {

namespace {

using config::ConfigError;
using config::format_number;
using config::Parameter;
using config::text_parameter;
using config::YamlFile;
using config::YamlNode;

constexpr std::array<std::string_view, 5> kRoleWords{"all", "acquisition", "estimation_primary", "estimation_backup",
                                                     "health"};
constexpr std::array<std::string_view, 2> kProfileWords{"loopback", "deployment"};
constexpr std::array<std::string_view, 2> kLinkWords{"serial", "udp"};

constexpr std::array kTopParameters{
    Parameter{"role", "-", 0.0, 0.0, 4.0,
              "what this computer runs: all (the whole chain in one process), acquisition, estimation_primary, "
              "estimation_backup or health",
              false, kRoleWords},
    Parameter{"triggers_per_rev", "triggers", 7.0, 1.0, 255.0,
              "N, the triggers per revolution the trigger generator fires (paper §4.2); a whole number", true},
    Parameter{"max_rpm", "rpm", 300.0, 10.0, 3000.0,
              "the highest rotor speed of the installation: the link budget's trigger rate is max_rpm / 60 x N"},
    Parameter{"blobs_per_frame", "blobs", 8.0, 1.0, 32.0,
              "the most blobs a camera sends in one frame (its configured maximum): the link budget's frame size, "
              "8 + 6 n + 5 bytes; a whole number",
              true},
    Parameter{"max_link_load_fraction", "fraction", 1.0, 0.1, 1.0,
              "the share of a serial line the frames may take at the highest trigger rate; below 1 keeps a margin"},
    Parameter{"dds_profile", "-", 0.0, 0.0, 1.0,
              "the DDS participant profile (platform/dds): loopback (this machine only) or deployment (the "
              "interfaces below)",
              false, kProfileWords},
    text_parameter("dds_interfaces", "IPv4 list", "",
                   "deployment profile: the interfaces DDS uses, comma-separated IPv4 addresses; empty: the "
                   "profile's own"),
    Parameter{"dds_domain", "domain", 0.0, 0.0, 232.0, "the DDS domain id; a whole number", true},
    text_parameter("dds_partition", "name", "", "the DDS partition of every RSMS topic; empty: the default partition"),
};

constexpr std::array kLinkParameters{
    Parameter{"link", "-", 0.0, 0.0, 1.0, "serial (RS-422 through a tty) or udp (the wireless bench set-up)", false,
              kLinkWords},
    text_parameter("device", "path", "",
                   "serial: the tty (/dev/ttyUSB0, a udev symlink); it must exist and open; required"),
    Parameter{"baud", "baud", 115200.0, 1200.0, 4000000.0,
              "serial: the bit rate, 8N1, one of the termios rates; it must carry the link budget", true},
    text_parameter("bind_address", "IPv4", "127.0.0.1", "udp: the local address the link listens on"),
    Parameter{"port", "port", 0.0, 0.0, 65535.0, "udp: the local port; required (1 to 65535)", true},
    text_parameter("peer", "IPv4", "", "udp: the address of the sender (the camera or trigger unit); empty: any"),
};

constexpr std::array kBladeParameters{
    Parameter{"blade_id", "id", 0.0, 0.0, 15.0, "the blade this target is on; unique in the file; a whole number",
              true},
    text_parameter("calibration", "path", "", "the blade's stereo calibration file (rsms calibrate); required"),
    text_parameter("target", "path", "", "the blade's target file (the disk layout); required"),
};

constexpr std::array<std::string_view, 3> kTopSections{"trigger", "blades", "health"};
constexpr std::array<std::string_view, 2> kBladeSections{"left", "right"};
constexpr std::array<std::string_view, 2> kSerialOnly{"device", "baud"};
constexpr std::array<std::string_view, 3> kUdpOnly{"bind_address", "port", "peer"};

// The rates boost::asio's serial_port sets on Linux (termios B* constants).
constexpr std::array<unsigned, 22> kBaudRates{1200,    1800,    2400,    4800,    9600,    19200,  38400,   57600,
                                              115200,  230400,  460800,  500000,  576000,  921600, 1000000, 1152000,
                                              1500000, 2000000, 2500000, 3000000, 3500000, 4000000};

std::string baud_list() {
  std::string list;
  for (unsigned b : kBaudRates) list += (list.empty() ? "" : ", ") + std::to_string(b);
  return list;
}

bool is_ipv4(const std::string& text) {
  in_addr a{};
  return inet_pton(AF_INET, text.c_str(), &a) == 1;
}

// A path of the file made absolute from the deployment file's folder.
std::string resolved(const std::string& deployment_path, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(deployment_path).parent_path() / path).lexically_normal().string();
}

config::ParameterWording wording(std::string_view what) { return config::ParameterWording{what}; }

LinkSettings read_link(const YamlFile& file, const YamlNode& map) {
  config::ParameterValues v(kLinkParameters, wording("is not a link key"));
  v.load(file, map);
  LinkSettings link;
  link.name = map.name();
  link.kind = v.text("link") == "serial" ? LinkKind::serial : LinkKind::udp;
  const auto& foreign = link.kind == LinkKind::serial ? std::span<const std::string_view>(kUdpOnly)
                                                      : std::span<const std::string_view>(kSerialOnly);
  for (const std::string& key : map.keys()) {
    if (std::find(foreign.begin(), foreign.end(), key) != foreign.end()) {
      throw ConfigError(file.path(), map[key].name(), "is not a key of a " + std::string(v.text("link")) + " link",
                        map[key].text(),
                        link.kind == LinkKind::serial ? "link, device, baud" : "link, bind_address, port, peer");
    }
  }
  if (link.kind == LinkKind::serial) {
    link.device = resolved(file.path(), std::string(v.text("device")));
    link.baud = static_cast<unsigned>(v.get("baud"));
    if (link.device.empty())
      throw ConfigError(file.path(), link.name + ".device", "is missing", "", "the tty of a serial link");
    if (std::find(kBaudRates.begin(), kBaudRates.end(), link.baud) == kBaudRates.end())
      throw ConfigError(file.path(), link.name + ".baud", "is not a standard baud rate", std::to_string(link.baud),
                        "one of " + baud_list());
  } else {
    link.bind_address = std::string(v.text("bind_address"));
    link.port = static_cast<unsigned short>(v.get("port"));
    link.peer = std::string(v.text("peer"));
    if (!is_ipv4(link.bind_address))
      throw ConfigError(file.path(), link.name + ".bind_address", "is not an IPv4 address", link.bind_address,
                        "a dotted quad such as 10.61.0.2");
    if (link.port == 0) throw ConfigError(file.path(), link.name + ".port", "is missing", "", "1 to 65535");
    if (!link.peer.empty() && !is_ipv4(link.peer))
      throw ConfigError(file.path(), link.name + ".peer", "is not an IPv4 address", link.peer,
                        "a dotted quad, or empty for any sender");
  }
  return link;
}

void check_budget(const DeploymentConfig& c, const LinkSettings& link, const LinkLoad& load) {
  if (link.kind != LinkKind::serial || load.fits(c.max_link_load_fraction)) return;
  const double needed_baud = load.needed_bit_rate / c.max_link_load_fraction;
  char bound[256];
  std::snprintf(bound, sizeof bound, "at least %.0f baud: %s at %g/rev and %g rpm%s", std::ceil(needed_baud),
                describe(load).c_str(), static_cast<double>(c.triggers_per_rev), c.max_rpm,
                c.max_link_load_fraction < 1.0
                    ? (", at most " + format_number(c.max_link_load_fraction) + " of the line").c_str()
                    : "");
  throw ConfigError(c.path, link.name + ".baud", "cannot carry the link budget", std::to_string(link.baud), bound);
}

// What the acquisition component can carry (deployment_links.hpp): one kind of link and one baud rate for a blade's
// two cameras, and no sender filter on a camera's UDP link (its UdpLink takes any sender), so a peer there would be
// a key that is silently not enforced.
void check_camera_pair(const DeploymentConfig& c, const BladeSettings& b) {
  if (b.right.kind != b.left.kind) {
    throw ConfigError(c.path, b.right.name + ".link", "differs from " + b.left.name + ".link",
                      b.right.kind == LinkKind::serial ? "serial" : "udp",
                      std::string(b.left.kind == LinkKind::serial ? "serial" : "udp") +
                          ": the acquisition reads a blade's two cameras on one kind of link");
  }
  if (b.left.kind == LinkKind::serial && b.right.baud != b.left.baud) {
    throw ConfigError(c.path, b.right.name + ".baud", "differs from " + b.left.name + ".baud",
                      std::to_string(b.right.baud),
                      std::to_string(b.left.baud) + ": the acquisition reads a blade's two cameras at one baud rate");
  }
  for (const LinkSettings* l : {&b.left, &b.right}) {
    if (!l->peer.empty()) {
      throw ConfigError(c.path, l->name + ".peer", "is not enforced on a camera link yet", l->peer,
                        "empty (only the trigger link filters its sender)");
    }
  }
}

void check_unique(const DeploymentConfig& c) {
  std::map<std::string, std::string> used;  // device or "address:port" -> the link that has it
  std::vector<const LinkSettings*> links{&c.trigger};
  for (const auto& b : c.blades) {
    links.push_back(&b.left);
    links.push_back(&b.right);
  }
  for (const LinkSettings* l : links) {
    const std::string what = l->kind == LinkKind::serial ? l->device : l->bind_address + ":" + std::to_string(l->port);
    const auto [at, fresh] = used.emplace(what, l->name);
    if (!fresh) {
      throw ConfigError(c.path, l->name + (l->kind == LinkKind::serial ? ".device" : ".port"), "is used by two links",
                        what, "not the same as " + at->second);
    }
  }
  for (std::size_t i = 0; i < c.blades.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (c.blades[i].blade_id == c.blades[j].blade_id) {
        throw ConfigError(c.path, "blades[" + std::to_string(i) + "].blade_id", "is used twice",
                          std::to_string(c.blades[i].blade_id), "not the id of blades[" + std::to_string(j) + "]");
      }
    }
  }
}

void check_files(const DeploymentConfig& c) {
  for (std::size_t i = 0; i < c.blades.size(); ++i) {
    const std::string at = "blades[" + std::to_string(i) + "].";
    for (const auto& [key, path] :
         {std::pair{"calibration", &c.blades[i].calibration}, std::pair{"target", &c.blades[i].target}}) {
      const std::string problem = readable_file_problem(*path);
      if (!problem.empty())
        throw ConfigError(c.path, at + key, "cannot be read", *path + ": " + problem,
                          std::string("a readable ") + key + " file");
    }
  }
}

void check_devices(const DeploymentConfig& c) {
  std::vector<const LinkSettings*> links{&c.trigger};
  for (const auto& b : c.blades) {
    links.push_back(&b.left);
    links.push_back(&b.right);
  }
  for (const LinkSettings* l : links) {
    if (l->kind != LinkKind::serial) continue;
    const std::string problem = serial_device_problem(l->device);
    if (!problem.empty()) {
      throw ConfigError(c.path, l->name + ".device", "cannot be opened", l->device + ": " + problem,
                        "a terminal this process may read and write");
    }
  }
}

}  // namespace

std::string_view to_string(Role role) noexcept { return kRoleWords[static_cast<std::size_t>(role)]; }

bool opens_devices(Role role) noexcept { return role == Role::all || role == Role::acquisition; }

double DeploymentConfig::max_trigger_rate_hz() const noexcept { return trigger_rate_hz(max_rpm, triggers_per_rev); }

std::span<const config::Parameter> deployment_parameters() { return kTopParameters; }
std::span<const config::Parameter> link_parameters() { return kLinkParameters; }
std::span<const config::Parameter> blade_parameters() { return kBladeParameters; }

DeploymentConfig load_deployment(const std::string& path, DeploymentChecks checks) {
  const YamlFile file = config::read_map_file(path, "deployment keys");
  config::ParameterValues top(kTopParameters, wording("is not a deployment key"));
  top.load(file, file.root(), kTopSections);

  DeploymentConfig c;
  c.path = path;
  c.role = static_cast<Role>(static_cast<int>(top.get("role")));
  c.triggers_per_rev = static_cast<int>(top.get("triggers_per_rev"));
  c.max_rpm = top.get("max_rpm");
  c.blobs_per_frame = static_cast<int>(top.get("blobs_per_frame"));
  c.max_link_load_fraction = top.get("max_link_load_fraction");
  c.dds.profile = std::string(top.text("dds_profile"));
  c.dds.interfaces = dds::split_list(std::string(top.text("dds_interfaces")));
  for (const std::string& address : c.dds.interfaces) {
    if (!is_ipv4(address))
      throw ConfigError(path, "dds_interfaces", "is not a list of IPv4 addresses", address,
                        "dotted quads, comma-separated");
  }
  c.dds.domain = static_cast<int>(top.get("dds_domain"));
  c.dds.partition = std::string(top.text("dds_partition"));

  c.trigger = read_link(file, config::section(file, file.root(), "trigger", true));
  const auto blades = config::repeated_section(file, file.root(), "blades", 1, kMaxBlades);
  for (const YamlNode& map : blades) {
    config::ParameterValues v(kBladeParameters, wording("is not a blade key"));
    v.load(file, map, kBladeSections);
    BladeSettings b;
    b.blade_id = static_cast<int>(v.get("blade_id"));
    for (const auto& [key, into] : {std::pair{"calibration", &b.calibration}, std::pair{"target", &b.target}}) {
      *into = resolved(path, std::string(v.text(key)));
      if (into->empty())
        throw ConfigError(path, map.name() + "." + key, "is missing", "", std::string("the blade's ") + key + " file");
    }
    b.left = read_link(file, config::section(file, map, "left", true));
    b.right = read_link(file, config::section(file, map, "right", true));
    c.blades.push_back(std::move(b));
  }
  c.health = health::load_health_config(file, config::section(file, file.root(), "health", false));

  for (const auto& b : c.blades) check_camera_pair(c, b);
  check_unique(c);
  check_budget(c, c.trigger, trigger_link_load(c.max_trigger_rate_hz(), c.trigger.baud));
  for (const auto& b : c.blades) {
    for (const LinkSettings* l : {&b.left, &b.right})
      check_budget(c, *l,
                   camera_link_load(static_cast<std::size_t>(c.blobs_per_frame), c.max_trigger_rate_hz(), l->baud));
  }
  if (checks.files) check_files(c);
  if (checks.devices && opens_devices(c.role)) check_devices(c);
  return c;
}

std::string describe(const DeploymentConfig& c) {
  char line[4096];  // two paths of at most kMaxParameterTextBytes each, and the numbers
  std::string out;
  std::snprintf(line, sizeof line, "%s: role %s, %d/rev up to %g rpm (%.4g Hz), frames of up to %d blobs\n",
                c.path.c_str(), std::string(to_string(c.role)).c_str(), c.triggers_per_rev, c.max_rpm,
                c.max_trigger_rate_hz(), c.blobs_per_frame);
  out += line;
  const auto link_line = [&](const LinkSettings& l, const LinkLoad& load) {
    if (l.kind == LinkKind::serial) {
      std::snprintf(line, sizeof line, "  %-16s serial %s %u baud 8N1: %s, %.1f %% of the line (full at %.1f Hz)\n",
                    l.name.c_str(), l.device.c_str(), l.baud, describe(load).c_str(), 100.0 * load.load_fraction(),
                    saturation_rate_hz(load.frame_bytes, l.baud));
    } else {
      std::snprintf(line, sizeof line, "  %-16s udp %s:%u from %s\n", l.name.c_str(), l.bind_address.c_str(),
                    static_cast<unsigned>(l.port), l.peer.empty() ? "any sender" : l.peer.c_str());
    }
    out += line;
  };
  link_line(c.trigger, trigger_link_load(c.max_trigger_rate_hz(), c.trigger.baud));
  for (const auto& b : c.blades) {
    std::snprintf(line, sizeof line, "  blade %d: calibration %s, target %s\n", b.blade_id, b.calibration.c_str(),
                  b.target.c_str());
    out += line;
    for (const LinkSettings* l : {&b.left, &b.right})
      link_line(*l, camera_link_load(static_cast<std::size_t>(c.blobs_per_frame), c.max_trigger_rate_hz(), l->baud));
  }
  std::string interfaces;
  for (const auto& i : c.dds.interfaces) interfaces += (interfaces.empty() ? "" : ",") + i;
  std::snprintf(line, sizeof line, "  dds: profile %s, interfaces %s, domain %d, partition %s\n", c.dds.profile.c_str(),
                interfaces.empty() ? "(the profile's)" : interfaces.c_str(), c.dds.domain,
                c.dds.partition.empty() ? "(default)" : c.dds.partition.c_str());
  out += line;
  return out;
}

}  // namespace rsms::deployment
