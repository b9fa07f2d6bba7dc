#include "tools/view/view_model.hpp"

#include <cmath>
#include <cstdio>

#include "platform/dds/wire_names.hpp"
#include "tools/identity/text_digest.hpp"

namespace rsms::view {

using json::Json;
using rsms::dds::BusEvent;

const char* to_string(BusState state) {
  switch (state) {
    case BusState::kWaiting:
      return "waiting";
    case BusState::kLive:
      return "live";
    case BusState::kNoPublisher:
      return "no_publisher";
    case BusState::kPublisherGone:
      return "publisher_gone";
    case BusState::kPublisherLost:
      return "publisher_lost";
    case BusState::kDataStopped:
      break;
  }
  return "data_stopped";
}

namespace {

Json counts_json(const pai::StatusCounts& c) {
  return Json{{"VALID", c.valid},     {"RECOVERED", c.recovered}, {"DEGRADED", c.degraded},
              {"INVALID", c.invalid}, {"MISSING", c.missing},     {"total", c.total()}};
}

// An angle of a point: null for a gap (the page draws a break there, never a value).
Json angle_or_null(double deg) { return std::isfinite(deg) ? Json(deg) : Json(nullptr); }

Json point_json(const ViewPoint& p) {
  const ViewSample& s = p.sample;
  return Json{{"blade", s.blade},
              {"t_ns", s.trigger_time_ns},
              {"rev", s.revolution},
              {"az", s.azimuth_deg},
              {"lag", angle_or_null(s.lag_deg)},
              {"flap", angle_or_null(s.flap_deg)},
              {"pitch", angle_or_null(s.pitch_deg)},
              {"status", rsms::dds::to_string(s.status)},
              {"n", p.represents},
              {"rx_ms", static_cast<double>(s.received_wall_ns) * 1e-6}};
}

// An angle's harmonics: null coefficients when the revolution is not determined (never unusable numbers).
Json angle_json(const rsms::AngleHarmonics& a, bool determined) {
  if (!determined) return Json{{"mean", nullptr}, {"c1", nullptr}, {"s1", nullptr}};
  return Json{{"mean", a.mean_deg()},
              {"c1", a.cos_deg().empty() ? Json(nullptr) : Json(a.cos_deg()[0])},
              {"s1", a.sin_deg().empty() ? Json(nullptr) : Json(a.sin_deg()[0])}};
}

}  // namespace

ViewModel::ViewModel(ViewModelOptions options) : options_(options) {}

void ViewModel::on_blade_state(const rsms::BladeState& s, std::int64_t received_wall_ns) {
  counts_.add(s.status());
  BladeEntry& blade = blades_[s.blade_id()];
  blade.counts.add(s.status());
  blade.trigger_times_ns.push_back(s.trigger_time_ns());
  while (blade.trigger_times_ns.size() > options_.rate_window) blade.trigger_times_ns.pop_front();
  bus_state_ = BusState::kLive;  // a sample is the proof that data flow, whatever was said before
  if (pending_size_ >= options_.pending_bound) {
    ++pending_dropped_;  // only if no update was taken for a long time: memory stays bounded
    return;
  }
  pending_[s.blade_id()].push_back(ViewSample{s.blade_id(), s.trigger_time_ns(), s.revolution(), s.azimuth_deg(),
                                              s.lag_deg(), s.flap_deg(), s.pitch_deg(), s.status(), received_wall_ns});
  ++pending_size_;
}

void ViewModel::on_harmonics(const rsms::RotorHarmonics& h) {
  BladeEntry& blade = blades_[h.blade_id()];
  blade.rpm = h.rpm();
  blade.revolution = h.revolution();
  const bool d = h.determined();
  pending_harmonics_.push_back(Json{{"blade", h.blade_id()},
                                    {"rev", h.revolution()},
                                    {"rpm", h.rpm()},
                                    {"determined", d},
                                    {"samples_used", h.samples_used()},
                                    {"samples_expected", h.samples_expected()},
                                    {"lag", angle_json(h.lag(), d)},
                                    {"flap", angle_json(h.flap(), d)},
                                    {"pitch", angle_json(h.pitch(), d)},
                                    {"tpp_long", d ? Json(h.tpp_longitudinal_tilt_deg()) : Json(nullptr)},
                                    {"tpp_lat", d ? Json(h.tpp_lateral_tilt_deg()) : Json(nullptr)}});
}

void ViewModel::on_health(const rsms::HealthStatus& h, std::int64_t now_wall_ns) {
  HealthEntry& e = health_[{std::string(h.component_name()), std::string(h.unit_name())}];
  const std::string reason(h.reason());
  const bool first = e.received_wall_ns == 0;
  if (first || e.state != h.state() || e.reason != reason) e.changed_wall_ns = now_wall_ns;
  e.state = h.state();
  e.reason = reason;
  e.received_wall_ns = now_wall_ns;
}

void ViewModel::on_session(const rsms::SessionConfiguration& s) {
  session_ =
      Json{{"name", std::string(s.session_name())},
           {"software_version", std::string(s.software_version())},
           {"source_revision", std::string(s.source_revision())},
           {"start_wall_time_ns", s.start_wall_time_ns()},
           {"triggers_per_rev", s.triggers_per_rev()},
           {"nominal_rpm", s.nominal_rpm()},
           {"calibration",
            Json{{"digest", rsms::tools::text_digest(s.calibration_yaml())}, {"bytes", s.calibration_yaml().size()}}},
           {"target", Json{{"digest", rsms::tools::text_digest(s.target_yaml())}, {"bytes", s.target_yaml().size()}}}};
}

void ViewModel::on_bus_event(const BusEvent& event) {
  if (event.topic != "rsms/BladeState") return;
  switch (event.kind) {
    case BusEvent::Kind::kWriterMatched:
      writers_ = event.count;
      ever_matched_ = true;
      if (bus_state_ != BusState::kDataStopped) bus_state_ = BusState::kLive;
      return;
    case BusEvent::Kind::kWriterUnmatched:
      writers_ = event.count;
      if (writers_ <= 0) bus_state_ = BusState::kPublisherGone;
      return;
    case BusEvent::Kind::kLivelinessLost:
      if (bus_state_ != BusState::kPublisherGone) bus_state_ = BusState::kPublisherLost;
      return;
    case BusEvent::Kind::kLivelinessRecovered:
      if (bus_state_ == BusState::kPublisherLost) bus_state_ = BusState::kLive;
      return;
    case BusEvent::Kind::kDeadlineMissed:
      ++deadline_misses_;
      if (bus_state_ == BusState::kLive) bus_state_ = BusState::kDataStopped;
      return;
    case BusEvent::Kind::kSampleLost:
      return;
  }
}

std::string ViewModel::banner() const {
  switch (bus_state_) {
    case BusState::kNoPublisher:
      return "NO PUBLISHER: no BladeState writer on this domain yet (is `rsms run` running?)";
    case BusState::kPublisherGone:
      return "PUBLISHER GONE: BladeState publisher gone (" + std::to_string(writers_) + " left)";
    case BusState::kPublisherLost:
      return "PUBLISHER LOST: BladeState publisher lost: liveliness lease expired";
    case BusState::kDataStopped:
      return "DATA STOPPED: no BladeState within the deadline (2 trigger periods)";
    case BusState::kWaiting:
    case BusState::kLive:
      break;
  }
  return {};
}

Json ViewModel::panels(std::int64_t now_wall_ns) const {
  Json health = Json::array();
  for (const auto& [key, e] : health_) {
    health.push_back(Json{{"component", key.first},
                          {"unit", key.second},
                          {"level", rsms::dds::to_string(e.state)},
                          {"reason", e.reason},
                          {"changed_wall_ns", e.changed_wall_ns},
                          {"received_wall_ns", e.received_wall_ns}});
  }
  Json blades = Json::array();
  for (const auto& [id, b] : blades_) {
    Json rate = nullptr;
    if (b.trigger_times_ns.size() >= 2 && b.trigger_times_ns.back() > b.trigger_times_ns.front()) {
      rate = static_cast<double>(b.trigger_times_ns.size() - 1) * 1e9 /
             static_cast<double>(b.trigger_times_ns.back() - b.trigger_times_ns.front());
    }
    blades.push_back(Json{{"blade", id},
                          {"counts", counts_json(b.counts)},
                          {"trigger_rate_hz", rate},
                          {"rpm", b.revolution > 0 || b.rpm > 0 ? Json(b.rpm) : Json(nullptr)},
                          {"revolution", b.revolution}});
  }
  return Json{{"now_wall_ns", now_wall_ns},
              {"bus", Json{{"state", to_string(bus_state_)},
                           {"banner", banner()},
                           {"writers", writers_},
                           {"deadline_misses", deadline_misses_}}},
              {"session", session_},
              {"counts", counts_json(counts_)},
              {"blades", blades},
              {"health", health}};
}

Json ViewModel::snapshot(std::int64_t now_wall_ns) const {
  Json j{{"type", "snapshot"}, {"seq", update_seq_}};
  j.update(panels(now_wall_ns));
  j["points"] = Json::array();
  j["harmonics"] = Json::array();
  return j;
}

Json ViewModel::take_update(std::chrono::nanoseconds since_start, std::int64_t now_wall_ns) {
  if (bus_state_ == BusState::kWaiting && writers_ <= 0 && counts_.total() == 0 &&
      since_start >= options_.no_publisher_after) {
    bus_state_ = BusState::kNoPublisher;
  }
  Json points = Json::array();
  for (auto& [blade, samples] : pending_) {
    for (const ViewPoint& p : decimate(samples, options_.bucket_ns)) points.push_back(point_json(p));
    samples.clear();
  }
  pending_size_ = 0;
  Json j{{"type", "update"}, {"seq", ++update_seq_}};
  j.update(panels(now_wall_ns));
  j["points"] = std::move(points);
  j["harmonics"] = std::exchange(pending_harmonics_, Json::array());
  j["samples_dropped_in_server"] = pending_dropped_;
  return j;
}

}  // namespace rsms::view
