#pragma once
// One Fast DDS participant of an RSMS process, with its publisher, subscriber and topics.
// Why a class of ours: the XML profiles must be loaded explicitly before the participant is created
// (DDS-NOTES), and entities must be deleted before the participant, in reverse order, or the process can crash
// at exit. Writers and readers (typed_writer.hpp, typed_reader.hpp) must be destroyed before their participant:
// declare the participant first in the owning class.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "platform/dds/topics.hpp"

namespace rsms::dds {

// A DDS entity could not be created or configured; the message says which and with what.
struct DdsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The participant profiles of rsms_dds_profiles.xml, and their short names ("loopback", "deployment").
inline constexpr const char* kLoopbackProfile = "rsms.participant.loopback";
inline constexpr const char* kDeploymentProfile = "rsms.participant.deployment";

struct ParticipantOptions {
  int domain_id = 0;  // 0..232 (RTPS port mapping)
  // Participant profile in the profiles file, or its short name; empty: $RSMS_DDS_PROFILE, else loopback.
  std::string profile;
  // A non-loopback profile only: the IPv4 addresses of the interfaces to use (they replace the profile's
  // whitelist) and the unicast discovery peers (added to its initial peers). Empty: $RSMS_DDS_INTERFACES and
  // $RSMS_DDS_PEERS (comma-separated), else the profile's own.
  std::vector<std::string> interfaces;
  std::vector<std::string> initial_peers;
  // A non-loopback profile only: the discovery servers this participant is a client of ("ip:port;ip:port",
  // position = server id). Empty: $RSMS_DDS_DISCOVERY_SERVER, else none.
  std::string discovery_servers;
  std::string profiles_file;  // empty: default_profiles_file()
  std::string partition;      // empty: the default partition; tests use a unique one
  std::string name = "rsms";  // participant name seen by discovery tools
  // DDS Security (security.hpp, docs/security.md): non-empty, the participant authenticates with the
  // identity of `security_role` found in `security_dir`, under the governance and permissions there. The files
  // are checked first (SecurityError naming the file); empty, the participant is unsecured.
  std::string security_dir;
  std::string security_role;
};

// The profiles file shipped with the project: $RSMS_DDS_PROFILES if set, else share/rsms/dds/rsms_dds_profiles.xml
// found beside the executable (platform/runtime/data_paths.hpp).
std::string default_profiles_file();

// The participant profile `options` select: its full name ("loopback" -> rsms.participant.loopback), after
// $RSMS_DDS_PROFILE when options.profile is empty.
std::string selected_profile(const ParticipantOptions& options);

// "a, b,c" -> {"a", "b", "c"}; empty items dropped.
std::vector<std::string> split_list(const std::string& text);

class DdsParticipant {
 public:
  explicit DdsParticipant(const ParticipantOptions& options);  // throws DdsError
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  // The topic of `spec` with the type `type` (registered once); created on first use.
  eprosima::fastdds::dds::Topic* topic(const TopicSpec& spec, eprosima::fastdds::dds::TypeSupport type);

  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  int domain_id() const { return domain_id_; }
  const std::string& profile() const { return profile_; }              // the participant profile it was created from
  bool secure() const { return secure_; }                              // created with DDS Security
  const std::string& security_role() const { return security_role_; }  // its identity, when secure()

  // The name a participant on the bus gave itself (ParticipantOptions::name, e.g. "rsms-estimation-primary"),
  // from the handle of any of its writers or readers as handle_to_string renders it (the first 24 hex digits
  // are the participant's GUID prefix); empty when it was never discovered. Remembered after it leaves, so a
  // lost writer can still be named. Thread-safe.
  std::string peer_name(const std::string& entity_handle_hex) const;

 private:
  // Records every participant discovery (on a Fast DDS thread): GUID prefix -> name.
  class PeerDirectory : public eprosima::fastdds::dds::DomainParticipantListener {
   public:
    void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                  eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
    std::string name_of(const std::string& prefix_hex) const;

   private:
    mutable std::mutex mutex_;
    std::map<std::string, std::string> names_;
  };

  void teardown();

  int domain_id_;
  std::string profile_;
  bool secure_ = false;
  std::string security_role_;
  PeerDirectory peers_;  // declared before the participant: it must outlive it
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace rsms::dds
