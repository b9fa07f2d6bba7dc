#pragma once
// The RSMS topics: the name every process (and every integrator's DDS implementation) uses, and the XML
// profiles that fix their QoS (rsms_dds_profiles.xml).
namespace rsms::dds {

struct TopicSpec {
  const char* topic_name;
  const char* writer_profile;
  const char* reader_profile;
};

inline constexpr TopicSpec kStereoCentroidsTopic{"rsms/StereoCentroids", "rsms.StereoCentroids.writer",
                                                 "rsms.StereoCentroids.reader"};
inline constexpr TopicSpec kBladeStateTopic{"rsms/BladeState", "rsms.BladeState.writer", "rsms.BladeState.reader"};
inline constexpr TopicSpec kRotorHarmonicsTopic{"rsms/RotorHarmonics", "rsms.RotorHarmonics.writer",
                                                "rsms.RotorHarmonics.reader"};
inline constexpr TopicSpec kRotorStateTopic{"rsms/RotorState", "rsms.RotorState.writer", "rsms.RotorState.reader"};
inline constexpr TopicSpec kSessionConfigurationTopic{"rsms/SessionConfiguration", "rsms.SessionConfiguration.writer",
                                                      "rsms.SessionConfiguration.reader"};
inline constexpr TopicSpec kHealthStatusTopic{"rsms/HealthStatus", "rsms.HealthStatus.writer",
                                              "rsms.HealthStatus.reader"};

}  // namespace rsms::dds
