#include "flight/deployment_links.hpp"

namespace rsms::deployment {

namespace {

// Whatever the links: the blade, N, and the triggers from the trigger unit. A link's values of the other kind keep
// the component's defaults (a UDP camera pair keeps its default baud rate, which it never uses).
acquisition::AcquisitionConfig with_triggers(const DeploymentConfig& config, const BladeSettings& b,
                                             acquisition::AcquisitionConfig a) {
  a.trigger_source = acquisition::TriggerSource::kExternal;
  a.trigger.triggers_per_rev = config.triggers_per_rev;
  a.assembler.triggers_per_rev = static_cast<std::uint16_t>(config.triggers_per_rev);
  a.assembler.blade_id = static_cast<std::uint16_t>(b.blade_id);
  return a;
}

}  // namespace

acquisition::AcquisitionConfig acquisition_config(const DeploymentConfig& config, std::size_t blade) {
  const BladeSettings& b = config.blades.at(blade);
  acquisition::AcquisitionConfig a;
  // load_deployment() refused a blade whose two links differ in kind or baud rate: one value holds both here.
  a.link = b.left.kind == LinkKind::serial ? acquisition::CameraLinkKind::kSerial : acquisition::CameraLinkKind::kUdp;
  if (a.link == acquisition::CameraLinkKind::kSerial) {
    a.serial_devices = {b.left.device, b.right.device};
    a.baud_rate = b.left.baud;
    return with_triggers(config, b, a);
  }
  a.udp[0].bind_address = b.left.bind_address;
  a.udp[0].port = b.left.port;
  a.udp[1].bind_address = b.right.bind_address;
  a.udp[1].port = b.right.port;
  return with_triggers(config, b, a);
}

acquisition::TriggerLinkConfig trigger_link_config(const DeploymentConfig& config) {
  const LinkSettings& t = config.trigger;
  acquisition::TriggerLinkConfig l;
  l.kind = t.kind == LinkKind::serial ? acquisition::TriggerLinkKind::kSerial : acquisition::TriggerLinkKind::kUdp;
  if (l.kind == acquisition::TriggerLinkKind::kSerial) {
    l.serial.device = t.device;
    l.serial.baud_rate = t.baud;
    return l;
  }
  l.udp.bind_address = t.bind_address;
  l.udp.port = t.port;
  l.udp_peer = t.peer;
  return l;
}

dds::ParticipantOptions participant_options(const DeploymentConfig& config, const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = config.dds.domain;
  o.profile = config.dds.profile;
  o.interfaces = config.dds.interfaces;
  o.partition = config.dds.partition;
  o.name = name;
  return o;
}

}  // namespace rsms::deployment
