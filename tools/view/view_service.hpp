#pragma once
// The live view's component: DDS readers of BladeState, RotorHarmonics, HealthStatus and SessionConfiguration
// feed the view model (view_model.hpp) on its strand, and a timer pushes one update to every browser per push
// period through the web server (web_server.hpp).
// Why this shape: a DDS callback must never block the bus or the publisher (intraprocess delivery runs on the
// writer's thread, DDS-NOTES), so a callback only copies the sample into a post to the strand; the model is
// touched there alone; the server never waits for a browser.
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <memory>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/RotorHarmonicsPubSubTypes.h"
#include "rsms_idl/SessionConfigurationPubSubTypes.h"
#include "tools/view/view_model.hpp"
#include "tools/view/web_server.hpp"

namespace rsms::view {

struct ViewServiceOptions {
  std::chrono::milliseconds push_period{100};  // one update message per browser per period
  ViewModelOptions model;
};

// What the service counted, for the summary line at exit.
struct ViewSummary {
  std::uint64_t samples_seen = 0;
  std::uint64_t updates_pushed = 0;
  std::uint64_t messages_dropped = 0;  // by every browser's queue, gone ones included
  BusState bus_state = BusState::kWaiting;
};

class ViewService {
 public:
  // Readers are created at once on `participant` (which must outlive the service); pushing starts with start().
  ViewService(platform::Runtime& runtime, dds::DdsParticipant& participant, WebServer& server,
              ViewServiceOptions options = {});
  ~ViewService();
  ViewService(const ViewService&) = delete;
  ViewService& operator=(const ViewService&) = delete;

  void start();
  // Stops the timer; safe from any thread. The readers stop with the service.
  void stop();
  // Read after the runtime stopped (or on the strand).
  ViewSummary summary() const;

 private:
  void tick();
  template <typename F>
  void on_strand(F&& f);

  platform::Strand strand_;
  WebServer& server_;
  ViewServiceOptions options_;
  ViewModel model_;
  boost::asio::steady_timer timer_;
  std::chrono::steady_clock::time_point start_;
  std::uint64_t updates_pushed_ = 0;
  // Readers last: destroyed first, so that no callback runs into a half-destroyed service.
  std::unique_ptr<dds::TypedReader<BladeStatePubSubType>> states_;
  std::unique_ptr<dds::TypedReader<RotorHarmonicsPubSubType>> harmonics_;
  std::unique_ptr<dds::TypedReader<HealthStatusPubSubType>> health_;
  std::unique_ptr<dds::TypedReader<SessionConfigurationPubSubType>> sessions_;
};

}  // namespace rsms::view
