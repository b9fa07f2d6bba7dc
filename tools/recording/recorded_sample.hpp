#pragma once
// What a recording holds: samples of the five RSMS topics, each with the instant the recorder received it
// and its place in the order of arrival over all topics.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/RotorHarmonicsPubSubTypes.h"
#include "rsms_idl/SessionConfigurationPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"

namespace rsms::recording {

// The recorded topics. The enumerator is the index of the type in RecordedSample.
enum class Topic : std::size_t {
  kStereoCentroids,
  kBladeState,
  kRotorHarmonics,
  kHealthStatus,
  kSessionConfiguration,
};
inline constexpr std::size_t kTopicCount = 5;
inline constexpr std::array<Topic, kTopicCount> kAllTopics{Topic::kStereoCentroids, Topic::kBladeState,
                                                           Topic::kRotorHarmonics, Topic::kHealthStatus,
                                                           Topic::kSessionConfiguration};

using RecordedSample = std::variant<rsms::StereoCentroids, rsms::BladeState, rsms::RotorHarmonics, rsms::HealthStatus,
                                    rsms::SessionConfiguration>;

struct Arrival {
  std::int64_t recv_time_ns = 0;  // when the recorder received it, host steady clock (CLOCK_MONOTONIC), ns
  RecordedSample sample;
};

inline Topic topic_of(const RecordedSample& sample) { return static_cast<Topic>(sample.index()); }

// The topic of a sample type: topic_of_type<rsms::BladeState>() == Topic::kBladeState.
template <typename Sample, std::size_t I = 0>
constexpr Topic topic_of_type() {
  if constexpr (std::is_same_v<std::variant_alternative_t<I, RecordedSample>, Sample>) {
    return static_cast<Topic>(I);
  } else {
    return topic_of_type<Sample, I + 1>();
  }
}

// "StereoCentroids", "BladeState", ... (the IDL type name; the CSV file names and summaries use it).
std::string_view topic_name(Topic topic);
// Per-topic counts as a JSON object keyed by topic_name: {"StereoCentroids": 3, "BladeState": 3, ...}.
std::string counts_json(const std::array<std::uint64_t, kTopicCount>& counts);
// The SQL table of the topic: "stereo_centroids", "blade_state", "rotor_harmonics", "health_status", "session".
std::string_view table_name(Topic topic);

// The sample's CDR bytes exactly as Fast DDS puts them on the wire (encapsulation header included).
std::vector<std::uint8_t> to_cdr(const RecordedSample& sample);
// Rebuilds the sample of `topic` from its CDR bytes; throws std::runtime_error on malformed bytes.
RecordedSample from_cdr(Topic topic, std::span<const std::uint8_t> cdr);
// The same into an existing sample of one of the five types, whose sequences and strings keep their
// capacity: a loop decoding row after row into one sample allocates nothing once it has seen the largest.
template <typename Sample>
void from_cdr(std::span<const std::uint8_t> cdr, Sample& into);

}  // namespace rsms::recording
