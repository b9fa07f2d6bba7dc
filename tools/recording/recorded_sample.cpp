#include "tools/recording/recorded_sample.hpp"

#include "tools/recording/text_format.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastcdr/exceptions/NotEnoughMemoryException.h>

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

}  // namespace

// What the generated PubSubType::deserialize does, without its per-call costs: it wraps the bytes in a
// FastBuffer and a DDS_CDR Cdr, reads the encapsulation and then the sample; but its construction computes
// the type's maximum size (a loop over every bounded sequence element) and mallocs a key buffer, and the
// payload it needs is one more malloc and copy of the bytes. Reading the bytes in place gives the same sample.
template <typename Sample>
void from_cdr(std::span<const std::uint8_t> cdr, Sample& into) {
  // FastBuffer wants a char* that is not null (an empty span may have none), but deserialization only reads.
  static char no_bytes = 0;
  char* bytes = cdr.empty() ? &no_bytes : reinterpret_cast<char*>(const_cast<std::uint8_t*>(cdr.data()));
  eprosima::fastcdr::FastBuffer buffer(bytes, cdr.size());
  eprosima::fastcdr::Cdr deser(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    deser.read_encapsulation();
    into.deserialize(deser);
  } catch (const eprosima::fastcdr::exception::NotEnoughMemoryException&) {
    // The generated code turns this one into `false` (DDS-NOTES): the message says how many bytes there were.
    throw std::runtime_error("malformed CDR bytes (" + std::to_string(cdr.size()) + " bytes)");
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw std::runtime_error(std::string("malformed CDR bytes: ") + e.what());
  }
}

template void from_cdr(std::span<const std::uint8_t>, rsms::StereoCentroids&);
template void from_cdr(std::span<const std::uint8_t>, rsms::BladeState&);
template void from_cdr(std::span<const std::uint8_t>, rsms::RotorHarmonics&);
template void from_cdr(std::span<const std::uint8_t>, rsms::HealthStatus&);
template void from_cdr(std::span<const std::uint8_t>, rsms::SessionConfiguration&);

namespace {

template <typename Sample>
RecordedSample deserialize(std::span<const std::uint8_t> cdr) {
  Sample sample;
  from_cdr(cdr, sample);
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
