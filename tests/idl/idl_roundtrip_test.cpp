// Round trip of every wire type through the generated Fast CDR code: what a writer serialises, a reader
// gets back field for field; keyed types produce a key that depends on the key fields only.
#include <gtest/gtest.h>

#include <cstdint>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/RotorHarmonicsPubSubTypes.h"
#include "rsms_idl/RotorStatePubSubTypes.h"
#include "rsms_idl/SessionConfigurationPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"
#include "tests/support/requirement_tag.hpp"

namespace {

template <typename PubSubType, typename T>
T round_trip(const T& sent) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  T copy = sent;
  EXPECT_TRUE(type.serialize(&copy, &payload));
  T received;
  EXPECT_TRUE(type.deserialize(&payload, &received));
  return received;
}

template <typename PubSubType, typename T>
eprosima::fastrtps::rtps::InstanceHandle_t key_of(T sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
  EXPECT_TRUE(type.getKey(&sample, &handle, false));
  return handle;
}

rsms::BladeState make_blade_state() {
  rsms::BladeState s;
  s.blade_id(3);
  s.seq_no(123456789012ULL);
  s.revolution(4242);
  s.k(6);
  s.azimuth_deg(308.5714);
  s.trigger_time_ns(-17);
  s.trigger_extrapolated(true);
  s.lag_deg(-13.25);
  s.flap_deg(17.75);
  s.pitch_deg(-21.5);
  s.t_mm({0.25, -0.5, 1.125});
  s.sigma_lag_deg(0.011);
  s.sigma_flap_deg(0.022);
  s.sigma_pitch_deg(0.083);
  s.status(rsms::sample_status::RECOVERED);
  s.reason("disk C displaced: residual 1.9 mm with 8 disks, 0.02 mm with 7");
  s.disks_used(7);
  s.dropped_disk('C');
  s.residual_mm(0.021);
  s.host_latency_ns(85000);
  return s;
}

rsms::Coordinate coordinate(double value, double rate, double sigma, double rate_sigma) {
  rsms::Coordinate c;
  c.value_deg(value);
  c.rate_deg_s(rate);
  c.sigma_deg(sigma);
  c.rate_sigma_deg_s(rate_sigma);
  return c;
}

// A four-blade state (two cyclics would need B >= 5; four blades have x_1c, x_1s and x_d).
rsms::RotorState make_rotor_state() {
  rsms::RotorState s;
  s.rotor_id(0);
  s.seq_no(98765432101ULL);
  s.revolution(321);
  s.k(60);
  s.azimuth_deg(354.1);
  s.rpm(258.0);
  s.trigger_time_ns(7'000'000'123LL);
  s.trigger_utc_ns(1'797'000'000'000'000'001LL);
  s.clock_synchronised(true);
  s.estimate(rsms::rotor_estimate::MULTI_BLADE_TRANSFORM);
  s.blade_count(4);
  for (std::uint16_t b = 0; b < 4; ++b) {
    rsms::BladeContribution c;
    c.blade_id(b);
    c.blade_status(b == 2 ? rsms::sample_status::MISSING : rsms::sample_status::VALID);
    c.updated(b != 2);
    c.gated(false);
    c.coast_time_s(b == 2 ? 0.0116 : 0.0);
    s.blades().push_back(c);
  }
  s.status(rsms::sample_status::DEGRADED);
  s.reason("blade 2 coasting 11.6 ms (MISSING)");
  s.gated_samples(3);
  s.flap().collective(coordinate(4.0, 0.01, 0.02, 0.5));
  s.flap().cyclic_cos().push_back(coordinate(-1.5, -0.2, 0.03, 0.7));
  s.flap().cyclic_sin().push_back(coordinate(0.8, 0.1, 0.03, 0.7));
  s.flap().has_differential(true);
  s.flap().differential(coordinate(0.05, 0.0, 0.04, 0.9));
  s.pitch().collective(coordinate(10.0, 0.0, 0.05, 1.0));
  s.host_latency_ns(42'000);
  return s;
}

}  // namespace

TEST(IdlRoundTrip, RotorStateSurvivesSerialisation) {
  RSMS_VERIFIES("LLR-IDL-001", "LLR-ROT-001");
  const rsms::RotorState sent = make_rotor_state();
  const rsms::RotorState received = round_trip<rsms::RotorStatePubSubType>(sent);
  EXPECT_TRUE(received == sent);
  EXPECT_EQ(received.estimate(), rsms::rotor_estimate::MULTI_BLADE_TRANSFORM);
  ASSERT_EQ(received.blades().size(), 4u);
  EXPECT_EQ(received.blades()[2].blade_status(), rsms::sample_status::MISSING);
  EXPECT_DOUBLE_EQ(received.blades()[2].coast_time_s(), 0.0116);
  ASSERT_EQ(received.flap().cyclic_cos().size(), 1u);
  EXPECT_DOUBLE_EQ(received.flap().cyclic_cos()[0].value_deg(), -1.5);
  EXPECT_DOUBLE_EQ(received.flap().differential().rate_sigma_deg_s(), 0.9);
  EXPECT_EQ(received.trigger_utc_ns(), sent.trigger_utc_ns());
  // The type's bounds carry the largest rotor of issue 18 (B = 7: three cyclics, seven blades).
  rsms::RotorState largest = sent;
  largest.blades().resize(7);
  largest.flap().cyclic_cos().resize(3);
  largest.flap().cyclic_sin().resize(3);
  EXPECT_TRUE(round_trip<rsms::RotorStatePubSubType>(largest) == largest);
}

TEST(IdlKeys, RotorStateKeyIsTheRotorIdOnly) {
  RSMS_VERIFIES("LLR-ROT-001");
  rsms::RotorState a = make_rotor_state();
  rsms::RotorState b = make_rotor_state();
  b.seq_no(1);
  b.flap().collective().value_deg(-2.0);
  EXPECT_EQ(key_of<rsms::RotorStatePubSubType>(a), key_of<rsms::RotorStatePubSubType>(b));
  b.rotor_id(1);
  EXPECT_NE(key_of<rsms::RotorStatePubSubType>(a), key_of<rsms::RotorStatePubSubType>(b));
}

TEST(IdlRoundTrip, BladeStateSurvivesSerialisation) {
  RSMS_VERIFIES("LLR-IDL-001");
  const rsms::BladeState sent = make_blade_state();
  const rsms::BladeState received = round_trip<rsms::BladeStatePubSubType>(sent);
  EXPECT_TRUE(received == sent);
  EXPECT_EQ(received.status(), rsms::sample_status::RECOVERED);
  EXPECT_EQ(received.dropped_disk(), 'C');
  EXPECT_EQ(received.t_mm()[2], 1.125);
  EXPECT_EQ(received.reason(), sent.reason());
}

TEST(IdlRoundTrip, StereoCentroidsSurvivesSerialisation) {
  RSMS_VERIFIES("LLR-IDL-001");
  rsms::StereoCentroids sent;
  sent.blade_id(1);
  sent.seq_no(99);
  sent.revolution(14);
  sent.k(1);
  sent.triggers_per_rev(7);
  sent.azimuth_deg(51.43);
  sent.trigger_time_ns(1'700'000'000'123LL);
  sent.complete(false);
  sent.reason("camera-R: no frame 12 ms after trigger");
  for (int i = 0; i < 8; ++i) {
    rsms::Blob b;
    b.x_px(100.25f + static_cast<float>(i));
    b.y_px(200.5f - static_cast<float>(i));
    b.area_px(80.0f + static_cast<float>(i));
    sent.left().blobs().push_back(b);
  }
  sent.left().received(true);
  sent.left().frame_counter(4000000000U);
  sent.right().received(false);
  sent.frame_bytes_time_ns(1'700'000'000'999LL);
  const rsms::StereoCentroids received = round_trip<rsms::StereoCentroidsPubSubType>(sent);
  EXPECT_TRUE(received == sent);
  ASSERT_EQ(received.left().blobs().size(), 8u);
  EXPECT_FLOAT_EQ(received.left().blobs()[7].x_px(), 107.25f);
  EXPECT_TRUE(received.right().blobs().empty());
}

TEST(IdlRoundTrip, RotorHarmonicsSurvivesSerialisation) {
  RSMS_VERIFIES("LLR-IDL-001");
  rsms::RotorHarmonics sent;
  sent.blade_id(0);
  sent.revolution(77);
  sent.revolution_start_ns(5'000'000'000LL);
  sent.rpm(293.0);
  sent.samples_expected(7);
  sent.samples_used(6);
  sent.determined(true);
  sent.samples_missing(true);
  sent.flap().mean_deg(4.5);
  sent.flap().cos_deg({-1.25, 0.125});
  sent.flap().sin_deg({0.75, -0.0625});
  sent.lag().mean_deg(-2.0);
  sent.pitch().mean_deg(8.0);
  sent.tpp_longitudinal_tilt_deg(1.25);
  sent.tpp_lateral_tilt_deg(-0.75);
  const rsms::RotorHarmonics received = round_trip<rsms::RotorHarmonicsPubSubType>(sent);
  EXPECT_TRUE(received == sent);
  EXPECT_EQ(received.flap().cos_deg().size(), 2u);
  EXPECT_DOUBLE_EQ(received.flap().sin_deg()[1], -0.0625);
}

TEST(IdlRoundTrip, HealthStatusSurvivesSerialisation) {
  RSMS_VERIFIES("LLR-IDL-001");
  rsms::HealthStatus sent;
  sent.component_name("acquisition");
  sent.unit_name("camera-L");
  sent.seq_no(8);
  sent.time_ns(123);
  sent.state(rsms::health_state::DEGRADED);
  sent.reason("missing-frame rate 2.1 % over 10 s (warn 1 %)");
  sent.triggers(1000);
  sent.valid(990);
  sent.recovered(4);
  sent.degraded(0);
  sent.invalid(1);
  sent.missing(5);
  rsms::Counter c;
  c.name("crc_rejects");
  c.value(17);
  sent.counters().push_back(c);
  const rsms::HealthStatus received = round_trip<rsms::HealthStatusPubSubType>(sent);
  EXPECT_TRUE(received == sent);
  EXPECT_EQ(received.state(), rsms::health_state::DEGRADED);
  ASSERT_EQ(received.counters().size(), 1u);
  EXPECT_EQ(received.counters()[0].value(), 17u);
}

TEST(IdlRoundTrip, SessionConfigurationSurvivesSerialisation) {
  RSMS_VERIFIES("LLR-IDL-001");
  rsms::SessionConfiguration sent;
  sent.session_name("rsms-run");
  sent.start_time_ns(42);
  sent.start_wall_time_ns(1'797'000'000'000'000'000LL);
  sent.software_version("0.1.0");
  sent.source_revision("58f25a0");
  sent.triggers_per_rev(7);
  sent.nominal_rpm(293.0);
  sent.calibration_yaml(std::string("%YAML:1.0\n---\nimage_width: 640\n") + std::string(3000, '#'));
  sent.target_yaml("pattern: C\n");
  sent.config_yaml("rpm: 293\n");
  // Unbounded strings: the payload must be sized for this sample, not for the type's minimum.
  rsms::SessionConfigurationPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sent)());
  ASSERT_TRUE(type.serialize(&sent, &payload));
  rsms::SessionConfiguration received;
  ASSERT_TRUE(type.deserialize(&payload, &received));
  EXPECT_TRUE(received == sent);
  EXPECT_EQ(received.calibration_yaml().size(), sent.calibration_yaml().size());
}

TEST(IdlKeys, BladeStateKeyIsTheBladeIdOnly) {
  RSMS_VERIFIES("LLR-IDL-002");
  rsms::BladeState a = make_blade_state();
  rsms::BladeState b = make_blade_state();
  b.flap_deg(-3.0);
  b.seq_no(1);
  EXPECT_EQ(key_of<rsms::BladeStatePubSubType>(a), key_of<rsms::BladeStatePubSubType>(b));
  b.blade_id(4);
  EXPECT_NE(key_of<rsms::BladeStatePubSubType>(a), key_of<rsms::BladeStatePubSubType>(b));
}

TEST(IdlKeys, HealthStatusKeyIsComponentAndUnit) {
  RSMS_VERIFIES("LLR-IDL-002");
  rsms::HealthStatus a;
  a.component_name("acquisition");
  a.unit_name("camera-L");
  rsms::HealthStatus b = a;
  b.state(rsms::health_state::FAILED);
  EXPECT_EQ(key_of<rsms::HealthStatusPubSubType>(a), key_of<rsms::HealthStatusPubSubType>(b));
  b.unit_name("camera-R");
  EXPECT_NE(key_of<rsms::HealthStatusPubSubType>(a), key_of<rsms::HealthStatusPubSubType>(b));
}
