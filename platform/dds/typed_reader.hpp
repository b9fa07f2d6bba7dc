#pragma once
// A DataReader of one RSMS topic with its XML profile. Samples and bus events are handed to the owner's
// handlers ON A FAST DDS THREAD (or, intraprocess, on the writer's thread): handlers must only post the work
// to the owning component's strand, never do it there (ARCHITECTURE §3, DDS-NOTES).
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <array>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>

#include "platform/dds/bus_event.hpp"
#include "platform/dds/participant.hpp"

namespace rsms::dds {

// Renders an instance or writer handle as hex, so a bus event names its writer.
inline std::string handle_to_string(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  std::string out;
  char byte[3];
  for (std::size_t i = 0; i < 16; ++i) {  // an RTPS GUID: 12-byte prefix + 4-byte entity id
    std::snprintf(byte, sizeof byte, "%02x", static_cast<unsigned>(handle.value[i]));
    out += byte;
  }
  return out;
}

template <typename PubSubType>
class TypedReader {
 public:
  using Sample = typename PubSubType::type;
  struct Handlers {
    std::function<void(Sample&&)> on_sample;        // one call per valid sample, in order of arrival
    std::function<void(const BusEvent&)> on_event;  // optional
  };

  TypedReader(DdsParticipant& participant, const TopicSpec& spec, Handlers handlers)
      : subscriber_(participant.subscriber()), listener_(spec.topic_name, std::move(handlers)) {
    auto* topic = participant.topic(spec, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    eprosima::fastdds::dds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(spec.reader_profile, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw DdsError(std::string("no DDS reader profile '") + spec.reader_profile + "'");
    }
    reader_ = subscriber_->create_datareader(topic, qos, &listener_);
    if (reader_ == nullptr) {
      // Secured, the likely reason is the identity's permissions (Fast DDS only logs it).
      throw DdsError(std::string("cannot create a DDS reader on ") + spec.topic_name +
                     (participant.secure() ? std::string(" (DDS Security: do the permissions of role '") +
                                                 participant.security_role() + "' grant subscribing to it?)"
                                           : std::string()));
    }
  }
  ~TypedReader() {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  TypedReader(const TypedReader&) = delete;
  TypedReader& operator=(const TypedReader&) = delete;

  int matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    Listener(std::string topic, Handlers handlers) : topic_(std::move(topic)), handlers_(std::move(handlers)) {}

    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      eprosima::fastdds::dds::SampleInfo info;
      Sample sample;
      while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) note_writer(info.instance_handle, info.publication_handle);
        if (info.valid_data && handlers_.on_sample) handlers_.on_sample(std::move(sample));
        sample = Sample();
      }
    }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
      emit(status.current_count_change >= 0 ? BusEvent::Kind::kWriterMatched : BusEvent::Kind::kWriterUnmatched,
           handle_to_string(status.last_publication_handle), status.current_count);
    }
    void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override {
      const std::string instance = handle_to_string(status.last_instance_handle);
      const std::string writer = writer_of(status.last_instance_handle);
      emit(BusEvent::Kind::kDeadlineMissed, writer.empty() ? instance : writer, status.total_count, instance);
    }
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
      const std::string writer = handle_to_string(status.last_publication_handle);
      if (status.not_alive_count_change > 0) emit(BusEvent::Kind::kLivelinessLost, writer, status.not_alive_count);
      if (status.alive_count_change > 0) emit(BusEvent::Kind::kLivelinessRecovered, writer, status.alive_count);
    }
    void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                        const eprosima::fastdds::dds::SampleLostStatus& status) override {
      emit(BusEvent::Kind::kSampleLost, writer_of({}), status.total_count);
    }

   private:
    using Handle = eprosima::fastrtps::rtps::InstanceHandle_t;
    void emit(BusEvent::Kind kind, std::string writer, std::int32_t count, std::string instance = {}) {
      if (handlers_.on_event) handlers_.on_event(BusEvent{kind, topic_, std::move(writer), count, std::move(instance)});
    }
    // Which writer last wrote each instance (a few instances: one per blade), so that a deadline missed on an
    // instance names its writer. Fixed slots, no allocation per sample; the deadline callback runs on another
    // Fast DDS thread than the data.
    void note_writer(const Handle& instance, const Handle& writer) {
      const std::lock_guard lock(writers_mutex_);
      last_writer_ = writer;
      for (auto& slot : writers_) {
        if (slot.used && slot.instance == instance) {
          slot.writer = writer;
          return;
        }
      }
      for (auto& slot : writers_) {
        if (!slot.used) {
          slot = {true, instance, writer};
          return;
        }
      }
    }
    // The last writer of `instance`; with no instance given (sample lost), the last writer of any.
    std::string writer_of(const Handle& instance) const {
      const std::lock_guard lock(writers_mutex_);
      if (!instance.isDefined()) return last_writer_.isDefined() ? handle_to_string(last_writer_) : std::string();
      for (const auto& slot : writers_) {
        if (slot.used && slot.instance == instance) return handle_to_string(slot.writer);
      }
      return {};
    }
    struct Slot {
      bool used = false;
      Handle instance, writer;
    };
    std::string topic_;
    Handlers handlers_;
    mutable std::mutex writers_mutex_;
    std::array<Slot, 16> writers_{};
    Handle last_writer_;
  };

  eprosima::fastdds::dds::Subscriber* subscriber_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace rsms::dds
