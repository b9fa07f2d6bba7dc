#include "tools/recording/recorded_sample.hpp"

#include "tools/recording/text_format.hpp"

#include <fastcdr/exceptions/Exception.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace rsms::recording {

std::string counts_json(const std::array<std::uint64_t, kTopicCount>& counts) {
  std::string out = "{";
  for (const Topic topic : kAllTopics) {
    out += (out.size() == 1 ? "" : ", ") + json_string(topic_name(topic)) + ": " +
           std::to_string(counts[static_cast<std::size_t>(topic)]);
  }
  return out + "}";
}

std::string_view topic_name(Topic topic) {
  switch (topic) {
    case Topic::kStereoCentroids:
      return "StereoCentroids";
    case Topic::kBladeState:
      return "BladeState";
    case Topic::kRotorHarmonics:
      return "RotorHarmonics";
    case Topic::kHealthStatus:
      return "HealthStatus";
    case Topic::kSessionConfiguration:
      return "SessionConfiguration";
  }
  return "?";
}

std::string_view table_name(Topic topic) {
  switch (topic) {
    case Topic::kStereoCentroids:
      return "stereo_centroids";
    case Topic::kBladeState:
      return "blade_state";
    case Topic::kRotorHarmonics:
      return "rotor_harmonics";
    case Topic::kHealthStatus:
      return "health_status";
    case Topic::kSessionConfiguration:
      return "session";
  }
  return "?";
}

namespace {

template <typename Sample>
struct PubSubOf;
template <>
struct PubSubOf<rsms::StereoCentroids> {
  using type = rsms::StereoCentroidsPubSubType;
};
template <>
struct PubSubOf<rsms::BladeState> {
  using type = rsms::BladeStatePubSubType;
};
template <>
struct PubSubOf<rsms::RotorHarmonics> {
  using type = rsms::RotorHarmonicsPubSubType;
};
template <>
struct PubSubOf<rsms::HealthStatus> {
  using type = rsms::HealthStatusPubSubType;
};
template <>
struct PubSubOf<rsms::SessionConfiguration> {
  using type = rsms::SessionConfigurationPubSubType;
};

template <typename Sample>
std::vector<std::uint8_t> serialize(const Sample& sample) {
  typename PubSubOf<Sample>::type type;
  auto* data = const_cast<Sample*>(&sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("CDR serialization failed");
  return {payload.data, payload.data + payload.length};
}

template <typename Sample>
RecordedSample deserialize(std::span<const std::uint8_t> cdr) {
  typename PubSubOf<Sample>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
  if (!cdr.empty()) std::memcpy(payload.data, cdr.data(), cdr.size());
  payload.length = static_cast<std::uint32_t>(cdr.size());
  Sample sample;
  bool ok = false;
  try {  // generated code catches only NotEnoughMemoryException (DDS-NOTES)
    ok = type.deserialize(&payload, &sample);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw std::runtime_error(std::string("malformed CDR bytes: ") + e.what());
  }
  if (!ok) throw std::runtime_error("malformed CDR bytes (" + std::to_string(cdr.size()) + " bytes)");
  return sample;
}

}  // namespace

std::vector<std::uint8_t> to_cdr(const RecordedSample& sample) {
  return std::visit([](const auto& s) { return serialize(s); }, sample);
}

RecordedSample from_cdr(Topic topic, std::span<const std::uint8_t> cdr) {
  switch (topic) {
    case Topic::kStereoCentroids:
      return deserialize<rsms::StereoCentroids>(cdr);
    case Topic::kBladeState:
      return deserialize<rsms::BladeState>(cdr);
    case Topic::kRotorHarmonics:
      return deserialize<rsms::RotorHarmonics>(cdr);
    case Topic::kHealthStatus:
      return deserialize<rsms::HealthStatus>(cdr);
    case Topic::kSessionConfiguration:
      return deserialize<rsms::SessionConfiguration>(cdr);
  }
  throw std::runtime_error("unknown topic");
}

}  // namespace rsms::recording
