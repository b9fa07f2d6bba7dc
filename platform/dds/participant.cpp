#include "platform/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace rsms::dds {

std::string default_profiles_file() {
  if (const char* env = std::getenv("RSMS_DDS_PROFILES"); env != nullptr && *env != '\0') return env;
  return RSMS_DDS_PROFILES_DEFAULT;
}

namespace {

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

DdsParticipant::DdsParticipant(const ParticipantOptions& options) : domain_id_(options.domain_id) {
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw DdsError("DDS domain id " + std::to_string(options.domain_id) + " is outside 0..232");
  }
  const std::string file = options.profiles_file.empty() ? default_profiles_file() : options.profiles_file;
  load_profiles_once(file);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no DDS participant profile '" + options.profile + "' in " + file);
  }
  qos.name(options.name);
  participant_ = factory->create_participant(options.domain_id, qos);
  if (participant_ == nullptr)
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(options.domain_id));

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
