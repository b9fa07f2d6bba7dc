#pragma once
// What the live view (`rsms view`) shows, as a pure model: it takes the samples and bus events the process
// receives, with the time as an argument, and returns the JSON messages pushed to the browsers
// (tools/view/docs/README.md, "Messages"). No I/O, no clock, no DDS here: view_service.cpp does those.
//   - strip-chart points: each blade's BladeStates since the last update, decimated (decimation.hpp);
//   - harmonics per blade and revolution (coefficients null when the revolution is not determined);
//   - health: each component's (and unit's) level, reason and the UTC time its level or reason changed;
//   - the bus: a banner when no BladeState publisher is there, it went away, or the data stopped, in the words
//     of `rsms pai` (tools/pai/pai_model.cpp);
//   - the session: its identity (software, revision, calibration and target digests), N, nominal and measured
//     rpm, the measured trigger rate per blade, sample counts by status.
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "platform/dds/bus_event.hpp"
#include "rsms_idl/BladeState.h"
#include "rsms_idl/HealthStatus.h"
#include "rsms_idl/RotorHarmonics.h"
#include "rsms_idl/SessionConfiguration.h"
#include "tools/json/json.hpp"
#include "tools/pai/pai_model.hpp"
#include "tools/view/decimation.hpp"

namespace rsms::view {

struct ViewModelOptions {
  std::int64_t bucket_ns = 20'000'000;                                    // decimation bucket W (decimation.hpp)
  std::chrono::nanoseconds no_publisher_after = std::chrono::seconds(3);  // as `rsms pai`
  std::size_t rate_window = 64;         // trigger times per blade the rate is measured over
  std::size_t pending_bound = 100'000;  // samples kept between two updates, all blades
};

// The state of the BladeState bus as the banner shows it.
enum class BusState { kWaiting, kLive, kNoPublisher, kPublisherGone, kPublisherLost, kDataStopped };
const char* to_string(BusState state);

class ViewModel {
 public:
  explicit ViewModel(ViewModelOptions options = {});

  // `received_wall_ns`: UTC when the DDS reader received it (0: unknown), sent with its point so that the page
  // measures the delay from reception to its point on the page.
  void on_blade_state(const rsms::BladeState& state, std::int64_t received_wall_ns = 0);
  void on_harmonics(const rsms::RotorHarmonics& harmonics);
  // `now_wall_ns`: UTC now, ns since 1970: the time a level or reason changed, as the page shows it.
  void on_health(const rsms::HealthStatus& health, std::int64_t now_wall_ns);
  void on_session(const rsms::SessionConfiguration& session);
  void on_bus_event(const rsms::dds::BusEvent& event);

  // The update message: every point and harmonic since the last call (then forgotten), and the panels.
  // `since_start`: time since the view started (the no-publisher check); `now_wall_ns`: UTC now.
  json::Json take_update(std::chrono::nanoseconds since_start, std::int64_t now_wall_ns);
  // The panels alone (no points): what a browser that just connected is sent first.
  json::Json snapshot(std::int64_t now_wall_ns) const;

  BusState bus_state() const { return bus_state_; }
  std::uint64_t samples_seen() const { return counts_.total(); }
  std::uint64_t samples_dropped() const { return pending_dropped_; }

 private:
  json::Json panels(std::int64_t now_wall_ns) const;
  std::string banner() const;

  struct HealthEntry {
    rsms::health_state::HealthState state = rsms::health_state::OK;
    std::string reason;
    std::int64_t changed_wall_ns = 0;
    std::int64_t received_wall_ns = 0;
  };
  struct BladeEntry {
    pai::StatusCounts counts;
    std::deque<std::int64_t> trigger_times_ns;  // the last rate_window, for the measured trigger rate
    double rpm = 0;                             // of its last revolution
    std::uint32_t revolution = 0;
  };

  ViewModelOptions options_;
  std::map<std::uint16_t, std::vector<ViewSample>> pending_;  // per blade, since the last update
  std::size_t pending_size_ = 0;
  std::uint64_t pending_dropped_ = 0;
  json::Json pending_harmonics_ = json::Json::array();
  std::map<std::pair<std::string, std::string>, HealthEntry> health_;  // (component, unit)
  std::map<std::uint16_t, BladeEntry> blades_;
  pai::StatusCounts counts_;
  json::Json session_;  // null until a SessionConfiguration arrived
  BusState bus_state_ = BusState::kWaiting;
  int writers_ = 0;
  bool ever_matched_ = false;
  std::uint64_t deadline_misses_ = 0;
  std::uint64_t update_seq_ = 0;
};

}  // namespace rsms::view
