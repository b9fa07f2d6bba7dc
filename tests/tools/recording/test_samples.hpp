#pragma once
// Samples of every recorded topic with every field set to something recognisable, for round-trip tests.
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

#include "tools/recording/recorded_sample.hpp"

namespace rsms::test {

inline rsms::StereoCentroids centroids_sample(std::uint64_t seq) {
  rsms::StereoCentroids s;
  s.blade_id(1);
  s.seq_no(seq);
  s.revolution(static_cast<std::uint32_t>(seq / 7));
  s.k(static_cast<std::uint16_t>(seq % 7));
  s.triggers_per_rev(7);
  s.azimuth_deg(360.0 / 7.0 * static_cast<double>(seq % 7));
  s.trigger_time_ns(1'000'000'000 + static_cast<std::int64_t>(seq) * 28'571'428);
  s.trigger_extrapolated(seq % 5 == 0);
  s.complete(seq % 9 != 0);
  s.left().received(true);
  s.left().frame_counter(static_cast<std::uint32_t>(seq + 100));
  s.left().frame_flags(static_cast<std::uint8_t>(seq % 4));
  s.right().received(seq % 9 != 0);
  s.right().frame_counter(static_cast<std::uint32_t>(seq + 200));
  for (int i = 0; i < 8; ++i) {
    rsms::Blob b;
    b.x_px(100.25f + 10.0f * static_cast<float>(i) + 0.001f * static_cast<float>(seq));
    b.y_px(200.5f - 3.0f * static_cast<float>(i));
    b.area_px(300.0f + static_cast<float>(i));
    s.left().blobs().push_back(b);
    if (s.right().received()) s.right().blobs().push_back(b);
  }
  if (!s.complete()) s.reason("right: no frame, timeout 20 ms");
  s.frame_bytes_time_ns(s.trigger_time_ns() + 4'000'000);
  return s;
}

inline rsms::BladeState blade_state_sample(std::uint64_t seq) {
  rsms::BladeState s;
  s.blade_id(1);
  s.seq_no(seq);
  s.revolution(static_cast<std::uint32_t>(seq / 7));
  s.k(static_cast<std::uint16_t>(seq % 7));
  s.azimuth_deg(360.0 / 7.0 * static_cast<double>(seq % 7));
  s.trigger_time_ns(1'000'000'000 + static_cast<std::int64_t>(seq) * 28'571'428);
  s.trigger_extrapolated(seq % 5 == 0);
  s.lag_deg(-1.0 / 3.0 + 1e-3 * static_cast<double>(seq));
  s.flap_deg(2.0 / 3.0 + 1e-7 * static_cast<double>(seq));
  s.pitch_deg(7.123456789012345);
  s.t_mm({0.1, -0.2, 0.3});
  s.sigma_lag_deg(0.01);
  s.sigma_flap_deg(0.02);
  s.sigma_pitch_deg(0.03);
  s.status(seq % 4 == 0 ? rsms::sample_status::RECOVERED : rsms::sample_status::VALID);
  if (seq % 4 == 0) {
    s.reason("disk C dropped, residual 0.41 mm, \"spurious\"");
    s.dropped_disk('C');
    s.disks_used(7);
  } else {
    s.dropped_disk(' ');
    s.disks_used(8);
  }
  s.residual_mm(0.05);
  s.host_latency_ns(123456);
  return s;
}

inline rsms::RotorHarmonics harmonics_sample(std::uint32_t revolution) {
  rsms::RotorHarmonics s;
  s.blade_id(1);
  s.revolution(revolution);
  s.revolution_start_ns(1'000'000'000 + static_cast<std::int64_t>(revolution) * 200'000'000);
  s.rpm(293.5);
  s.samples_expected(7);
  s.samples_used(6);
  s.determined(true);
  s.samples_missing(true);
  for (rsms::AngleHarmonics* h : {&s.lag(), &s.flap(), &s.pitch()}) {
    h->mean_deg(1.5 + static_cast<double>(revolution));
    h->cos_deg({0.25, -0.125});
    h->sin_deg({0.5, 0.0625});
  }
  s.tpp_longitudinal_tilt_deg(0.25);
  s.tpp_lateral_tilt_deg(0.5);
  return s;
}

inline rsms::HealthStatus health_sample(std::uint64_t seq) {
  rsms::HealthStatus s;
  s.component_name("acquisition");
  s.unit_name("camera-L");
  s.seq_no(seq);
  s.time_ns(5'000'000'000 + static_cast<std::int64_t>(seq));
  s.state(seq == 0 ? rsms::health_state::OK : rsms::health_state::DEGRADED);
  s.reason(seq == 0 ? "" : "missing frames 3.1 % > 2 %");
  s.triggers(100 + seq);
  s.valid(90);
  s.recovered(5);
  s.degraded(0);
  s.invalid(2);
  s.missing(3 + seq);
  rsms::Counter c;
  c.name("crc_errors");
  c.value(17);
  s.counters().push_back(c);
  c.name("late \"frames\"");
  c.value(2);
  s.counters().push_back(c);
  return s;
}

inline rsms::SessionConfiguration session_sample(const std::string& calibration = "%YAML:1.0\nimage_width: 640\n",
                                                 const std::string& target = "%YAML:1.0\npattern: C\n") {
  rsms::SessionConfiguration s;
  s.session_name("rsms-test");
  s.start_time_ns(999);
  s.start_wall_time_ns(1'700'000'000'000'000'000);
  s.software_version("0.1.0");
  s.source_revision("abc123");
  s.triggers_per_rev(7);
  s.nominal_rpm(293.0);
  s.calibration_yaml(calibration);
  s.target_yaml(target);
  s.config_yaml("rig:\n  rpm: 293, \"nominal\"\n");
  return s;
}

// A fresh directory under the system temp dir, removed with the object.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("rsms-rec-test-" + std::to_string(getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

// The Fast DDS shared-memory files in /dev/shm (a clean shutdown must not leave new ones).
inline std::set<std::string> fastdds_shm_files() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("fastrtps_", 0) == 0 || name.rfind("fast_datasharing", 0) == 0) out.insert(name);
  }
  return out;
}

// The Fast DDS shared-memory files that exist now and did not exist in `before`.
inline std::set<std::string> new_fastdds_shm_files(const std::set<std::string>& before) {
  std::set<std::string> out;
  for (const auto& name : fastdds_shm_files()) {
    if (before.count(name) == 0) out.insert(name);
  }
  return out;
}

}  // namespace rsms::test
