#pragma once
// One Fast DDS participant of an RSMS process, with its publisher, subscriber and topics.
// Why a class of ours: the XML profiles must be loaded explicitly before the participant is created
// (DDS-NOTES), and entities must be deleted before the participant, in reverse order, or the process can crash
// at exit. Writers and readers (typed_writer.hpp, typed_reader.hpp) must be destroyed before their participant:
// declare the participant first in the owning class.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <stdexcept>
#include <string>

#include "platform/dds/topics.hpp"

namespace rsms::dds {

// A DDS entity could not be created or configured; the message says which and with what.
struct DdsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  int domain_id = 0;                                  // 0..232 (RTPS port mapping)
  std::string profile = "rsms.participant.loopback";  // participant profile in the profiles file
  std::string profiles_file;                          // empty: default_profiles_file()
  std::string partition;                              // empty: the default partition; tests use a unique one
  std::string name = "rsms";                          // participant name seen by discovery tools
};

// The profiles file shipped with the project: $RSMS_DDS_PROFILES if set, else the one in the source tree.
std::string default_profiles_file();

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

 private:
  void teardown();

  int domain_id_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace rsms::dds
