#pragma once
// A DataWriter of one RSMS topic with its XML profile; optional ownership strength (primary/backup).
#include <fastdds/dds/publisher/DataWriter.hpp>

#include <cstdint>
#include <optional>

#include "platform/dds/participant.hpp"

namespace rsms::dds {

template <typename PubSubType>
class TypedWriter {
 public:
  using Sample = typename PubSubType::type;

  // `ownership_strength`: the strength of this writer under exclusive ownership (higher wins).
  TypedWriter(DdsParticipant& participant, const TopicSpec& spec, std::optional<std::int32_t> ownership_strength = {})
      : publisher_(participant.publisher()) {
    auto* topic = participant.topic(spec, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    eprosima::fastdds::dds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(spec.writer_profile, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw DdsError(std::string("no DDS writer profile '") + spec.writer_profile + "'");
    }
    if (ownership_strength) qos.ownership_strength().value = static_cast<std::uint32_t>(*ownership_strength);
    writer_ = publisher_->create_datawriter(topic, qos);
    if (writer_ == nullptr) {
      // Secured, the likely reason is the identity's permissions (Fast DDS only logs it).
      throw DdsError(std::string("cannot create a DDS writer on ") + spec.topic_name +
                     (participant.secure() ? std::string(" (DDS Security: do the permissions of role '") +
                                                 participant.security_role() + "' grant publishing it?)"
                                           : std::string()));
    }
  }
  ~TypedWriter() { publisher_->delete_datawriter(writer_); }
  TypedWriter(const TypedWriter&) = delete;
  TypedWriter& operator=(const TypedWriter&) = delete;

  // Publishes one sample; false when Fast DDS refused it (for example history full under RELIABLE).
  bool write(const Sample& sample) { return writer_->write(const_cast<Sample*>(&sample)); }

  // Number of readers currently matched (discovery has completed with them).
  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  eprosima::fastdds::dds::DataWriter* native() { return writer_; }

 private:
  eprosima::fastdds::dds::Publisher* publisher_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace rsms::dds
