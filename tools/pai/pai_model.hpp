#pragma once
// What the Pilot Acoustic Indicator stand-in (`rsms pai`) shows, as a pure model: it takes the samples and bus
// events the process receives and returns the lines to print. Per revolution: flap mean, beta_1c, beta_1s,
// tip-path-plane tilt, the quality of that revolution's samples and the health; and, said plainly, when no
// publisher is there or the data stop. Repeated identical warnings are counted, not re-printed.
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "platform/dds/bus_event.hpp"
#include "rsms_idl/BladeState.h"
#include "rsms_idl/HealthStatus.h"
#include "rsms_idl/RotorHarmonics.h"

namespace rsms::pai {

struct StatusCounts {
  std::uint64_t valid = 0, recovered = 0, degraded = 0, invalid = 0, missing = 0;
  std::uint64_t total() const { return valid + recovered + degraded + invalid + missing; }
  void add(rsms::sample_status::SampleStatus status);
};

struct PaiSummary {
  std::uint64_t revolutions_seen = 0;  // RotorHarmonics received (one per blade and revolution)
  std::uint64_t samples_seen = 0;      // BladeState received
  StatusCounts samples;                // by status
  std::uint64_t deadline_misses = 0;   // BladeState deadline-missed events
  std::uint64_t publishers_lost = 0;   // liveliness lost or writer unmatched on BladeState
};

class PaiModel {
 public:
  using Lines = std::vector<std::string>;
  // `no_publisher_after`: how long to wait for a BladeState publisher before saying there is none.
  explicit PaiModel(std::chrono::nanoseconds no_publisher_after = std::chrono::seconds(3));

  Lines on_blade_state(const rsms::BladeState& state);
  Lines on_harmonics(const rsms::RotorHarmonics& harmonics);
  Lines on_health(const rsms::HealthStatus& health);
  Lines on_bus_event(const rsms::dds::BusEvent& event);
  // Called periodically with the time since start: the "no publisher" check.
  Lines on_tick(std::chrono::nanoseconds since_start);

  const PaiSummary& summary() const { return summary_; }

 private:
  std::string health_text() const;

  std::chrono::nanoseconds no_publisher_after_;
  PaiSummary summary_;
  int blade_state_writers_ = 0;
  bool warned_no_publisher_ = false;
  bool data_stopped_ = false;
  std::uint64_t repeated_stop_events_ = 0;
  std::map<std::pair<std::uint16_t, std::uint32_t>, StatusCounts> per_revolution_;  // (blade, revolution)
  std::map<std::pair<std::string, std::string>, rsms::HealthStatus> health_;        // (component, unit)
};

}  // namespace rsms::pai
