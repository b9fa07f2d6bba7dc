#include "tools/recording/replay_publisher.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>

#include <memory>
#include <thread>

#include "tools/recording/recorder.hpp"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace rsms::recording {

namespace {

const dds::TopicSpec& spec_of(Topic topic) {
  switch (topic) {
    case Topic::kStereoCentroids:
      return dds::kStereoCentroidsTopic;
    case Topic::kBladeState:
      return dds::kBladeStateTopic;
    case Topic::kRotorHarmonics:
      return dds::kRotorHarmonicsTopic;
    case Topic::kHealthStatus:
      return dds::kHealthStatusTopic;
    case Topic::kSessionConfiguration:
      break;
  }
  return dds::kSessionConfigurationTopic;
}

fdds::TypeSupport type_of(Topic topic) {
  switch (topic) {
    case Topic::kStereoCentroids:
      return fdds::TypeSupport(new rsms::StereoCentroidsPubSubType());
    case Topic::kBladeState:
      return fdds::TypeSupport(new rsms::BladeStatePubSubType());
    case Topic::kRotorHarmonics:
      return fdds::TypeSupport(new rsms::RotorHarmonicsPubSubType());
    case Topic::kHealthStatus:
      return fdds::TypeSupport(new rsms::HealthStatusPubSubType());
    case Topic::kSessionConfiguration:
      break;
  }
  return fdds::TypeSupport(new rsms::SessionConfigurationPubSubType());
}

// A writer of one topic for replay: the topic's profile with KEEP_ALL history (see the header).
class ReplayWriter {
 public:
  ReplayWriter(dds::DdsParticipant& participant, Topic topic) : publisher_(participant.publisher()) {
    const dds::TopicSpec& spec = spec_of(topic);
    auto* dds_topic = participant.topic(spec, type_of(topic));
    fdds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(spec.writer_profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw dds::DdsError(std::string("no DDS writer profile '") + spec.writer_profile + "'");
    }
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    // Room for a burst per instance; Fast DDS requires max_samples >= max_instances * per instance.
    auto& limits = qos.resource_limits();
    limits.max_samples_per_instance = 256;
    limits.max_samples = limits.max_instances > 0 ? limits.max_instances * limits.max_samples_per_instance : 5000;
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 200000000);
    // A full history waits for acknowledgments, which readers send in answer to heartbeats: the default
    // period of 3 s would throttle a fast replay to a history per 3 s.
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 20000000);
    writer_ = publisher_->create_datawriter(dds_topic, qos);
    if (writer_ == nullptr) throw dds::DdsError(std::string("cannot create a DDS writer on ") + spec.topic_name);
  }
  ~ReplayWriter() { publisher_->delete_datawriter(writer_); }
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;

  bool write(RecordedSample& sample) {
    return std::visit([this](auto& s) { return writer_->write(&s); }, sample);
  }
  int matched_readers() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  bool wait_acknowledged(std::chrono::milliseconds bound) {
    const auto seconds = static_cast<std::int32_t>(bound.count() / 1000);
    const auto nanos = static_cast<std::uint32_t>((bound.count() % 1000) * 1000000);
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds, nanos)) ==
           ReturnCode_t::RETCODE_OK;
  }

 private:
  fdds::Publisher* publisher_;
  fdds::DataWriter* writer_ = nullptr;
};

// Fewer than the smallest reader history depth of the RSMS profiles (BladeState readers keep 32 per blade).
constexpr std::uint64_t kAckEvery = 8;

bool stop(const ReplayOptions& options) { return options.stop_requested && options.stop_requested(); }

}  // namespace

ReplayResult replay_recording(RecordingReader& reader, dds::DdsParticipant& participant, const ReplayOptions& options) {
  using Clock = std::chrono::steady_clock;
  ReplayResult result;
  const auto counts = reader.row_counts();
  std::array<std::unique_ptr<ReplayWriter>, kTopicCount> writers;
  for (const Topic topic : kAllTopics) {
    const auto t = static_cast<std::size_t>(topic);
    if (counts[t] != 0) writers[t] = std::make_unique<ReplayWriter>(participant, topic);
  }

  if (options.wait_readers > 0) {
    const auto deadline = Clock::now() + options.wait_timeout;
    auto all_matched = [&] {
      for (const auto& w : writers) {
        if (w && w->matched_readers() < options.wait_readers) return false;
      }
      return true;
    };
    while (!all_matched() && Clock::now() < deadline && !stop(options)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    result.readers_matched = all_matched();
    // Our writers have seen the readers; give the readers' side of discovery a moment to see our writers, or
    // a VOLATILE reader can still miss the first samples.
    if (result.readers_matched) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }

  const auto start = Clock::now();
  auto last_progress = start;
  std::int64_t first_recv_ns = 0;
  bool first = true;
  const double rate = options.rate_factor > 0.0 ? options.rate_factor : 1.0;
  reader.for_each_arrival([&](Arrival&& arrival) {
    if (first) {
      first_recv_ns = arrival.recv_time_ns;
      first = false;
    }
    if (!options.as_fast_as_possible) {
      const auto offset = std::chrono::nanoseconds(
          static_cast<std::int64_t>(static_cast<double>(arrival.recv_time_ns - first_recv_ns) / rate));
      const auto due = start + offset;
      // Sleep in slices so that SIGINT is honoured within 100 ms even across a long recorded gap.
      while (Clock::now() < due) {
        if (stop(options)) break;
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(100)));
      }
    }
    if (stop(options)) {
      result.stopped = true;
      return false;
    }
    const auto t = arrival.sample.index();
    bool written = writers[t]->write(arrival.sample);
    // A full KEEP_ALL history blocks for max_blocking_time and then refuses: retry within the bound.
    const auto give_up = Clock::now() + options.wait_timeout;
    while (!written && Clock::now() < give_up && !stop(options)) written = writers[t]->write(arrival.sample);
    ++(written ? result.published[t] : result.refused[t]);
    // As fast as possible, but no faster than the readers acknowledge: a reader with a KEEP_LAST history
    // (every RSMS reader profile) would otherwise have samples replaced before its listener takes them.
    if (options.as_fast_as_possible && result.published[t] % kAckEvery == 0) {
      if (!writers[t]->wait_acknowledged(options.wait_timeout)) result.all_acknowledged = false;
    }
    const auto now = Clock::now();
    if (options.progress && now - last_progress >= std::chrono::seconds(5)) {
      last_progress = now;
      options.progress(std::chrono::duration<double>(now - start).count(), result.published);
    }
    return true;
  });
  for (const auto& w : writers) {
    if (w && !w->wait_acknowledged(options.wait_timeout)) result.all_acknowledged = false;
  }
  result.duration_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace rsms::recording
