#include "tools/pai/pai_model.hpp"

#include <cstdio>

#include "platform/dds/wire_names.hpp"

namespace rsms::pai {

namespace ss = rsms::sample_status;
namespace hs = rsms::health_state;
using rsms::dds::BusEvent;

void StatusCounts::add(ss::SampleStatus status) {
  switch (status) {
    case ss::VALID:
      ++valid;
      break;
    case ss::RECOVERED:
      ++recovered;
      break;
    case ss::DEGRADED:
      ++degraded;
      break;
    case ss::INVALID:
      ++invalid;
      break;
    case ss::MISSING:
      ++missing;
      break;
  }
}

namespace {

// How many revolutions of sample counts are kept while waiting for their harmonics: bounded memory.
constexpr std::size_t kRevolutionsKept = 64;

}  // namespace

PaiModel::PaiModel(std::chrono::nanoseconds no_publisher_after) : no_publisher_after_(no_publisher_after) {}

PaiModel::Lines PaiModel::on_blade_state(const rsms::BladeState& state) {
  Lines lines;
  ++summary_.samples_seen;
  summary_.samples.add(state.status());
  per_revolution_[{state.blade_id(), state.revolution()}].add(state.status());
  while (per_revolution_.size() > kRevolutionsKept) per_revolution_.erase(per_revolution_.begin());
  if (data_stopped_) {
    lines.push_back("data resumed (" + std::to_string(repeated_stop_events_) + " deadline misses while stopped)");
    data_stopped_ = false;
    repeated_stop_events_ = 0;
  }
  return lines;
}

PaiModel::Lines PaiModel::on_harmonics(const rsms::RotorHarmonics& h) {
  ++summary_.revolutions_seen;
  StatusCounts counts;
  if (const auto found = per_revolution_.find({h.blade_id(), h.revolution()}); found != per_revolution_.end()) {
    counts = found->second;
    per_revolution_.erase(found);
  }
  const double beta_1c = h.flap().cos_deg().empty() ? 0.0 : h.flap().cos_deg()[0];
  const double beta_1s = h.flap().sin_deg().empty() ? 0.0 : h.flap().sin_deg()[0];
  char text[320];
  if (h.determined()) {
    std::snprintf(text, sizeof text,
                  "rev %6u blade %u  rpm %6.1f  flap mean %7.3f  b1c %7.3f  b1s %7.3f  TPP tilt long %7.3f lat "
                  "%7.3f deg  samples %u/%u (V%llu R%llu D%llu I%llu M%llu)%s  health %s",
                  h.revolution(), h.blade_id(), h.rpm(), h.flap().mean_deg(), beta_1c, beta_1s,
                  h.tpp_longitudinal_tilt_deg(), h.tpp_lateral_tilt_deg(), h.samples_used(), h.samples_expected(),
                  static_cast<unsigned long long>(counts.valid), static_cast<unsigned long long>(counts.recovered),
                  static_cast<unsigned long long>(counts.degraded), static_cast<unsigned long long>(counts.invalid),
                  static_cast<unsigned long long>(counts.missing), h.samples_missing() ? " [samples missing]" : "",
                  health_text().c_str());
  } else {
    std::snprintf(text, sizeof text,
                  "rev %6u blade %u  rpm %6.1f  NOT DETERMINED: %u of %u samples usable, harmonics withheld  health %s",
                  h.revolution(), h.blade_id(), h.rpm(), h.samples_used(), h.samples_expected(), health_text().c_str());
  }
  return {text};
}

PaiModel::Lines PaiModel::on_health(const rsms::HealthStatus& health) {
  const auto key = std::make_pair(std::string(health.component_name()), std::string(health.unit_name()));
  const auto previous = health_.find(key);
  const bool changed = previous == health_.end() || previous->second.state() != health.state();
  health_[key] = health;
  if (!changed) return {};
  std::string source = key.first + (key.second.empty() ? "" : "/" + key.second);
  std::string line = "health " + source + ": " + rsms::dds::to_string(health.state());
  if (!std::string(health.reason()).empty()) line += " (" + std::string(health.reason()) + ")";
  return {line};
}

PaiModel::Lines PaiModel::on_bus_event(const BusEvent& event) {
  if (event.topic != "rsms/BladeState") return {};
  switch (event.kind) {
    case BusEvent::Kind::kWriterMatched:
      blade_state_writers_ = event.count;
      return {"BladeState publisher found (" + std::to_string(event.count) + " matched)"};
    case BusEvent::Kind::kWriterUnmatched:
      blade_state_writers_ = event.count;
      ++summary_.publishers_lost;
      return {"BladeState publisher gone (" + std::to_string(event.count) + " left)"};
    case BusEvent::Kind::kLivelinessLost:
      ++summary_.publishers_lost;
      return {"BladeState publisher lost: liveliness lease expired"};
    case BusEvent::Kind::kDeadlineMissed:
      ++summary_.deadline_misses;
      if (data_stopped_) {
        ++repeated_stop_events_;
        return {};
      }
      data_stopped_ = true;
      return {"DATA STOPPED: no BladeState within the deadline (2 trigger periods)"};
    case BusEvent::Kind::kLivelinessRecovered:
    case BusEvent::Kind::kSampleLost:
      return {};
  }
  return {};
}

PaiModel::Lines PaiModel::on_tick(std::chrono::nanoseconds since_start) {
  if (blade_state_writers_ > 0 || summary_.samples_seen > 0 || warned_no_publisher_) return {};
  if (since_start < no_publisher_after_) return {};
  warned_no_publisher_ = true;
  return {"NO PUBLISHER: no BladeState writer on this domain yet (is `rsms run` running?)"};
}

std::string PaiModel::health_text() const {
  if (health_.empty()) return "unknown";
  hs::HealthState worst = hs::OK;
  std::string where;
  for (const auto& [key, status] : health_) {
    if (status.state() != hs::OK && (worst == hs::OK || status.state() == hs::FAILED)) {
      worst = status.state();
      where = key.first + (key.second.empty() ? "" : "/" + key.second);
    }
  }
  return worst == hs::OK ? "OK" : std::string(rsms::dds::to_string(worst)) + " " + where;
}

}  // namespace rsms::pai
