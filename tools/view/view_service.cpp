#include "tools/view/view_service.hpp"

#include <boost/asio/post.hpp>

#include <utility>

namespace rsms::view {

namespace {

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

template <typename F>
void ViewService::on_strand(F&& f) {
  boost::asio::post(strand_, std::forward<F>(f));
}

ViewService::ViewService(platform::Runtime& runtime, dds::DdsParticipant& participant, WebServer& server,
                         ViewServiceOptions options)
    : strand_(runtime.make_strand()),
      server_(server),
      options_(options),
      model_(options.model),
      timer_(strand_),
      start_(std::chrono::steady_clock::now()) {
  // Each handler runs on a Fast DDS thread: it only moves the sample into a post to the strand.
  auto on_event = [this](const dds::BusEvent& e) { on_strand([this, e] { model_.on_bus_event(e); }); };
  states_ = std::make_unique<dds::TypedReader<BladeStatePubSubType>>(
      participant, dds::kBladeStateTopic,
      dds::TypedReader<BladeStatePubSubType>::Handlers{[this](BladeState&& s) {
                                                         const std::int64_t received = wall_now_ns();
                                                         on_strand([this, s = std::move(s), received] {
                                                           model_.on_blade_state(s, received);
                                                         });
                                                       },
                                                       on_event});
  harmonics_ = std::make_unique<dds::TypedReader<RotorHarmonicsPubSubType>>(
      participant, dds::kRotorHarmonicsTopic,
      dds::TypedReader<RotorHarmonicsPubSubType>::Handlers{
          [this](RotorHarmonics&& h) { on_strand([this, h = std::move(h)] { model_.on_harmonics(h); }); }, nullptr});
  health_ = std::make_unique<dds::TypedReader<HealthStatusPubSubType>>(
      participant, dds::kHealthStatusTopic,
      dds::TypedReader<HealthStatusPubSubType>::Handlers{[this](HealthStatus&& h) {
                                                           const std::int64_t now = wall_now_ns();
                                                           on_strand([this, h = std::move(h), now] {
                                                             model_.on_health(h, now);
                                                           });
                                                         },
                                                         nullptr});
  sessions_ = std::make_unique<dds::TypedReader<SessionConfigurationPubSubType>>(
      participant, dds::kSessionConfigurationTopic,
      dds::TypedReader<SessionConfigurationPubSubType>::Handlers{
          [this](SessionConfiguration&& s) { on_strand([this, s = std::move(s)] { model_.on_session(s); }); },
          nullptr});
}

ViewService::~ViewService() {
  // The readers go first (their callbacks post to this service), then the rest.
  states_.reset();
  harmonics_.reset();
  health_.reset();
  sessions_.reset();
}

void ViewService::start() {
  server_.start([this](std::uint64_t id) {
    on_strand([this, id] { server_.send_to(id, json::to_text(model_.snapshot(wall_now_ns()))); });
  });
  on_strand([this] { tick(); });
}

void ViewService::stop() {
  on_strand([this] { timer_.cancel(); });
}

void ViewService::tick() {
  const auto now = std::chrono::steady_clock::now();
  json::Json update = model_.take_update(now - start_, wall_now_ns());
  // What the server counts per browser goes into the data every browser receives: a stalled browser's drops
  // are visible to the others (and to tests).
  json::Json clients = json::Json::array();
  std::uint64_t dropped = server_.dropped_by_gone_clients();
  for (const ClientStats& c : server_.clients()) {
    clients.push_back(
        json::Json{{"id", c.id}, {"peer", c.peer}, {"sent", c.sent}, {"dropped", c.dropped}, {"queued", c.queued}});
    dropped += c.dropped;
  }
  update["server"] =
      json::Json{{"clients", std::move(clients)},
                 {"messages_dropped", dropped},
                 {"queue_bound", server_.options().client_queue},
                 {"push_period_ms", options_.push_period.count()},
                 {"bucket_ms", static_cast<double>(options_.model.bucket_ns) * 1e-6},
                 {"steady_ns", std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count()}};
  server_.broadcast(json::to_text(update));
  ++updates_pushed_;
  timer_.expires_at(now + options_.push_period);
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) tick();
  });
}

ViewSummary ViewService::summary() const {
  std::uint64_t dropped = server_.dropped_by_gone_clients();
  for (const ClientStats& c : server_.clients()) dropped += c.dropped;
  return {model_.samples_seen(), updates_pushed_, dropped, model_.bus_state()};
}

}  // namespace rsms::view
