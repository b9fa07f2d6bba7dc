#include "platform/dds/participant.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "platform/dds/interface_state.hpp"
#include "platform/dds/security.hpp"
#include "platform/runtime/data_paths.hpp"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace rsms::dds {

std::string default_profiles_file() {
  if (const char* env = std::getenv("RSMS_DDS_PROFILES"); env != nullptr && *env != '\0') return env;
  return platform::data_file("dds/rsms_dds_profiles.xml").string();
}

std::string selected_profile(const ParticipantOptions& options) {
  std::string name = options.profile;
  if (name.empty()) {
    const char* env = std::getenv("RSMS_DDS_PROFILE");
    name = env != nullptr && *env != '\0' ? env : kLoopbackProfile;
  }
  if (name == "loopback") return kLoopbackProfile;
  if (name == "deployment") return kDeploymentProfile;
  return name;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

namespace {

std::vector<std::string> list_or_env(const std::vector<std::string>& given, const char* variable) {
  if (!given.empty()) return given;
  const char* env = std::getenv(variable);
  return env != nullptr ? split_list(env) : std::vector<std::string>{};
}

// The interface list and peers a deployment names at run time, applied to the profile's QoS. Fast DDS 2.9
// XML cannot take environment variables, so the transport is built here: UDPv4 only, whitelist = `interfaces`,
// each of which must be an address of this host (else DdsError) whose link is up (waited for, kInterfaceWait).
// Unicast peers: the metatraffic unicast ports of participant ids 0..9 of the domain on each peer address
// (what Fast DDS derives from a port-less initial peer in XML).
constexpr std::chrono::milliseconds kInterfaceWait{30000};

void apply_network(fdds::DomainParticipantQos& qos, const std::string& profile, int domain,
                   const std::vector<std::string>& interfaces, const std::vector<std::string>& peers) {
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  if (interfaces.empty() && peers.empty()) return;
  if (profile == kLoopbackProfile) {
    throw DdsError(
        "DDS interfaces or peers were named (RSMS_DDS_INTERFACES / RSMS_DDS_PEERS) with the loopback "
        "profile " +
        profile + ": select a deployment profile (RSMS_DDS_PROFILE=deployment)");
  }
  for (const auto& list : {interfaces, peers}) {
    for (const auto& address : list) {
      if (!IPLocator::isIPv4(address)) throw DdsError("DDS interface or peer '" + address + "' is not an IPv4 address");
    }
  }
  if (!interfaces.empty()) {
    // Fast DDS reads the interfaces only now: a link that is down must come up first (interface_state.hpp).
    const auto not_running = wait_until_running(interfaces, kInterfaceWait, [](const std::string& down) {
      std::cerr << "rsms: DDS interface " << down << " is down or has no carrier: waiting up to "
                << std::chrono::duration_cast<std::chrono::seconds>(kInterfaceWait).count() << " s for it\n";
    });
    for (const auto& address : not_running) {
      throw DdsError(interface_state(address) == InterfaceState::kAbsent
                         ? "DDS interface " + address + " (RSMS_DDS_INTERFACES) is not an address of this host"
                         : "DDS interface " + address + " is still down or without a carrier after " +
                               std::to_string(kInterfaceWait.count() / 1000) + " s");
    }
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = interfaces;
    qos.transport().user_transports = {udp};
    qos.transport().use_builtin_transports = false;
  }
  const auto& ports = qos.wire_protocol().port;
  for (const auto& address : peers) {
    for (std::uint32_t id = 0; id < 10; ++id) {
      Locator_t peer;
      IPLocator::setIPv4(peer, address);
      peer.port = ports.portBase + ports.domainIDGain * static_cast<std::uint32_t>(domain) + ports.offsetd1 +
                  ports.participantIDGain * id;
      qos.wire_protocol().builtin.initialPeersList.push_back(peer);
    }
  }
}

// Makes the participant a client of the discovery servers `servers` names ("ip:port;ip:port", position =
// server id, as `fastdds discovery -i ID` expects): SPDP then goes to them by unicast, no multicast needed.
void apply_discovery_servers(fdds::DomainParticipantQos& qos, const std::string& profile, const std::string& servers) {
  if (servers.empty()) return;
  if (profile == kLoopbackProfile) {
    throw DdsError("DDS discovery servers were named (RSMS_DDS_DISCOVERY_SERVER) with the loopback profile " + profile +
                   ": select a deployment profile (RSMS_DDS_PROFILE=deployment)");
  }
  eprosima::fastdds::rtps::RemoteServerList_t list;
  if (!eprosima::fastdds::rtps::load_environment_server_info(servers, list) || list.empty()) {
    throw DdsError("DDS discovery servers '" + servers + "': expected ip:port, ';'-separated (position = server id)");
  }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers = list;
}

// Loads each profiles file once per process (the factory keeps them for every later participant).
void load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  const std::lock_guard lock(mutex);
  if (loaded.count(file) != 0) return;
  if (!std::filesystem::is_regular_file(file)) throw DdsError("DDS profiles file not found: " + file);
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS profiles file rejected by Fast DDS: " + file);
  }
  loaded.insert(file);
}

}  // namespace

DdsParticipant::DdsParticipant(const ParticipantOptions& options)
    : domain_id_(options.domain_id), profile_(selected_profile(options)) {
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw DdsError("DDS domain id " + std::to_string(options.domain_id) + " is outside 0..232");
  }
  const std::string file = options.profiles_file.empty() ? default_profiles_file() : options.profiles_file;
  load_profiles_once(file);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile_, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no DDS participant profile '" + profile_ + "' in " + file);
  }
  apply_network(qos, profile_, options.domain_id, list_or_env(options.interfaces, "RSMS_DDS_INTERFACES"),
                list_or_env(options.initial_peers, "RSMS_DDS_PEERS"));
  const char* servers_env = std::getenv("RSMS_DDS_DISCOVERY_SERVER");
  apply_discovery_servers(qos, profile_,
                          !options.discovery_servers.empty() ? options.discovery_servers
                          : servers_env != nullptr           ? std::string(servers_env)
                                                             : std::string());
  qos.name(options.name);
  if (!options.security_dir.empty()) {
    const SecurityFiles files = security_files(options.security_dir, options.security_role);
    validate_security_files(files);
    add_security_properties(qos, files);
    secure_ = true;
    security_role_ = options.security_role;
  }
  // No status callbacks on the participant (StatusMask::none): readers and writers keep their own listeners;
  // discovery callbacks are delivered regardless of the mask.
  participant_ = factory->create_participant(options.domain_id, qos, &peers_, fdds::StatusMask::none());
  if (participant_ == nullptr)
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(options.domain_id) +
                   (secure_ ? " with the security files of role '" + options.security_role + "' in " +
                                  options.security_dir + " (Fast DDS refused them; its log says why)"
                            : std::string()));

  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!options.partition.empty()) {
    publisher_qos.partition().push_back(options.partition.c_str());
    subscriber_qos.partition().push_back(options.partition.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    teardown();
    throw DdsError("cannot create the DDS publisher or subscriber");
  }
}

DdsParticipant::~DdsParticipant() { teardown(); }

void DdsParticipant::teardown() {
  if (participant_ == nullptr) return;
  // Writers and readers are gone by now (their owners declare the participant first); delete the rest in
  // reverse order of creation, then the participant.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

namespace {
std::string hex(const unsigned char* bytes, std::size_t size) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < size; ++i) {
    out += kDigits[bytes[i] >> 4];
    out += kDigits[bytes[i] & 0xf];
  }
  return out;
}
}  // namespace

void DdsParticipant::PeerDirectory::on_participant_discovery(
    fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  const auto& prefix = info.info.m_guid.guidPrefix;
  const std::lock_guard lock(mutex_);
  names_[hex(prefix.value, sizeof prefix.value)] = info.info.m_participantName.to_string();
}

std::string DdsParticipant::PeerDirectory::name_of(const std::string& prefix_hex) const {
  const std::lock_guard lock(mutex_);
  const auto found = names_.find(prefix_hex);
  return found == names_.end() ? std::string() : found->second;
}

std::string DdsParticipant::peer_name(const std::string& entity_handle_hex) const {
  return peers_.name_of(entity_handle_hex.substr(0, 24));
}

fdds::Topic* DdsParticipant::topic(const TopicSpec& spec, fdds::TypeSupport type) {
  const auto found = topics_.find(spec.topic_name);
  if (found != topics_.end()) return found->second;
  const std::string& type_name = type.get_type_name();
  if (participant_->register_type(type) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register DDS type " + type_name);
  }
  fdds::Topic* topic = participant_->create_topic(spec.topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError(std::string("cannot create DDS topic ") + spec.topic_name);
  topics_.emplace(spec.topic_name, topic);
  return topic;
}

}  // namespace rsms::dds
