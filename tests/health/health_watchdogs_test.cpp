// The health component's shell on real strands and a real DDS bus: the smoke test of its wiring (the timers, the
// pings posted to another io_context and answered back, the bus readers, the HealthStatus writer, the observer
// and the health log). The judging itself is tested by hand-advanced time in health_assessor_test.cpp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "health/health_component.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/wait_until.hpp"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

rsms::dds::ParticipantOptions unique_bus(const char* name) {
  rsms::dds::ParticipantOptions o;
  o.domain_id = 60 + static_cast<int>((getpid() + 29) % 150);
  o.partition = "rsms-health-watchdogs-" + std::to_string(getpid());
  o.name = name;
  return o;
}

std::chrono::nanoseconds now_ns() { return Clock::now().time_since_epoch(); }

// Every HealthStatus the observer saw, with the time it saw it, and the health log's lines.
struct Seen {
  std::mutex mutex;
  struct Entry {
    std::chrono::nanoseconds at;
    std::string source;
    rsms::health_state::HealthState state;
    std::string reason;
  };
  std::vector<Entry> entries;
  std::vector<std::string> log;
  void add(const rsms::HealthStatus& h) {
    const std::lock_guard lock(mutex);
    const std::string unit = h.unit_name().to_string();
    entries.push_back({now_ns(), h.component_name().to_string() + (unit.empty() ? "" : "/" + unit), h.state(),
                       h.reason().to_string()});
  }
  // The first status of `source` in `state` at or after `from`.
  std::optional<Entry> first(const std::string& source, rsms::health_state::HealthState state,
                             std::chrono::nanoseconds from) {
    const std::lock_guard lock(mutex);
    for (const auto& e : entries) {
      if (e.source == source && e.state == state && e.at >= from) return e;
    }
    return std::nullopt;
  }
};

double ms(std::chrono::nanoseconds d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

// Health on an io_context (and thread) of its own: a component that hangs the only thread of the process's main
// io_context is still reported (the way to run it when the main context has one thread). On the bus meanwhile the
// acquisition's StereoCentroids writer stops: the deadline missed is logged naming the writer.
TEST(HealthWatchdogs, HealthOnItsOwnContextReportsAComponentThatHangsTheMainContext) {
  RSMS_VERIFIES("LLR-HLT-006");
  RSMS_VERIFIES("LLR-HLT-011");
  rsms::platform::Runtime main_runtime(1);
  rsms::platform::Runtime health_runtime(1);
  rsms::dds::DdsParticipant participant(unique_bus("health-watchdogs-test"));
  rsms::dds::DdsParticipant acquisition_side(unique_bus("rsms-acquisition-smoke"));
  Seen seen;
  rsms::health::HealthComponentOptions options;
  options.watchdogs.estimation_ping = {50ms, 200ms};
  rsms::health::HealthComponent health(health_runtime.make_strand(), participant, options,
                                       [&](const rsms::HealthStatus& h) { seen.add(h); });
  rsms::platform::Strand estimation = main_runtime.make_strand();
  health.watch_strand("estimation", estimation);
  health.set_event_log([&](const std::string& line) {
    const std::lock_guard lock(seen.mutex);
    seen.log.push_back(line);
  });
  health.subscribe(participant);
  rsms::dds::TypedWriter<rsms::StereoCentroidsPubSubType> centroids(acquisition_side, rsms::dds::kStereoCentroidsTopic);
  ASSERT_TRUE(rsms::test::wait_until([&] { return centroids.matched_readers() >= 1; }, 5s));
  health.start();
  std::atomic<bool> release{false};
  std::atomic<std::int64_t> hang_start{0};
  boost::asio::steady_timer hang(main_runtime.context());
  hang.expires_after(200ms);
  hang.async_wait([&](const boost::system::error_code&) {
    boost::asio::post(estimation, [&] {
      hang_start = now_ns().count();
      while (!release) std::this_thread::sleep_for(1ms);
    });
  });
  std::thread main_thread([&] { main_runtime.run(5s); });
  std::thread health_thread([&] { health_runtime.run(5s); });
  std::uint64_t written = 0;
  for (; written < 4; ++written) {  // records at 35 Hz for 0.1 s, then none
    rsms::StereoCentroids r;
    r.seq_no(written);
    r.complete(true);
    ASSERT_TRUE(centroids.write(r));
    std::this_thread::sleep_for(28ms);
  }
  std::this_thread::sleep_for(600ms);
  release = true;
  main_runtime.stop();
  main_thread.join();
  health.stop([&] { health_runtime.stop(); });
  health_thread.join();
  const auto failed = seen.first("estimation", rsms::health_state::FAILED, std::chrono::nanoseconds(hang_start.load()));
  ASSERT_TRUE(failed.has_value());
  const double detect_ms = ms(failed->at - std::chrono::nanoseconds(hang_start.load()));
  std::printf("hung estimation strand (main context, 1 thread; health on its own): FAILED %.1f ms after the hang: %s\n",
              detect_ms, failed->reason.c_str());
  EXPECT_GE(detect_ms, 200.0);
  EXPECT_LE(detect_ms, 200.0 + 10.0 + 5.0 + 25.0);
  // The bus side: every record counted, the stopped writer's deadline logged with its participant's name.
  EXPECT_EQ(health.acquisition().records, written);
  EXPECT_GE(health.centroids_bus().deadlines_missed(), 1u);
  bool named = false;
  std::string all;
  for (const auto& line : seen.log) {
    all += line + "\n";
    const char* const expected =
        "bus rsms/StereoCentroids DEGRADED: deadline missed on rsms/StereoCentroids (writer rsms-acquisition-smoke (";
    named = named || line.rfind(expected, 0) == 0;
  }
  EXPECT_TRUE(named) << all;
}
