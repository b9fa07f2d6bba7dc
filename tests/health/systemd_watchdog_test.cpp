// The systemd service watchdog (health/systemd_watchdog.hpp): strokes as "WATCHDOG=1" datagrams on a
// NOTIFY_SOCKET of the test's own (a unix datagram socket, as systemd gives a unit), when the process counts as
// supervised, the stroke period's bound, and the health component on real strands that strokes systemd while
// every component answers and stops when one hangs.
#include "health/systemd_watchdog.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "health/health_component.hpp"
#include "tests/support/notify_socket.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using rsms::test::NotifySocket;

namespace {

// systemd's watchdog variables for this process while it lives.
struct UnitWatchdog {
  explicit UnitWatchdog(std::chrono::microseconds interval, pid_t pid = getpid()) {
    ::setenv("WATCHDOG_USEC", std::to_string(interval.count()).c_str(), 1);
    ::setenv("WATCHDOG_PID", std::to_string(pid).c_str(), 1);
  }
  ~UnitWatchdog() {
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
  }
};

}  // namespace

TEST(SystemdWatchdog, EachStrokeIsOneWatchdogDatagramAndNoSocketIsAFailedStroke) {
  RSMS_VERIFIES("LLR-PKG-006");
  {
    NotifySocket socket;
    rsms::health::SystemdWatchdog watchdog;
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(watchdog.stroke()) << watchdog.last_error();
    const auto got = socket.receive_for(200ms);
    ASSERT_EQ(got.size(), 3u);
    for (const auto& m : got) EXPECT_EQ(m.text, "WATCHDOG=1");
  }
  rsms::health::SystemdWatchdog unsupervised;  // NOTIFY_SOCKET unset again
  EXPECT_FALSE(unsupervised.stroke());
  EXPECT_EQ(unsupervised.last_error(), "systemd watchdog: NOTIFY_SOCKET is not set");
}

TEST(SystemdWatchdog, OnlyAUnitsWatchdogForThisProcessSupervisesItAndTheStrokePeriodMustFit) {
  RSMS_VERIFIES("LLR-PKG-006");
  using rsms::health::check_stroke_period;
  using rsms::health::systemd_watchdog_if_supervised;
  EXPECT_EQ(systemd_watchdog_if_supervised(100ms), nullptr);  // no WATCHDOG_USEC: not under a unit's watchdog
  {
    const UnitWatchdog unit(2s);
    EXPECT_NE(systemd_watchdog_if_supervised(100ms), nullptr);
    EXPECT_NE(systemd_watchdog_if_supervised(1000ms), nullptr);  // exactly half the interval
    try {
      (void)systemd_watchdog_if_supervised(1001ms);
      ADD_FAILURE() << "a stroke period above half the interval was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()),
                "external_watchdog_period_s is 1001 ms, more than half the systemd watchdog interval (WatchdogSec= "
                "2000 ms, bound 1000 ms)");
    }
  }
  {
    const UnitWatchdog parents(2s, getpid() + 1);  // the variables of another process (a parent's unit)
    EXPECT_EQ(systemd_watchdog_if_supervised(100ms), nullptr);
  }
  EXPECT_EQ(check_stroke_period(100ms, 200000us), "");
  EXPECT_NE(check_stroke_period(101ms, 200000us), "");
}

// The health component of a process under a unit with WatchdogSec=: it strokes systemd every stroke period while
// the watched strand answers, stops once the strand has hung past its fatal threshold, and strokes again after.
TEST(SystemdWatchdog, TheHealthLoopStrokesSystemdOnlyWhileEveryComponentAnswers) {
  RSMS_VERIFIES("LLR-PKG-007", "HLR-DEP-005");
  NotifySocket socket;
  const UnitWatchdog unit(1s);
  rsms::platform::Runtime main_runtime(1);
  rsms::platform::Runtime health_runtime(1);
  rsms::dds::ParticipantOptions bus;
  bus.domain_id = 60 + static_cast<int>((getpid() + 71) % 150);
  bus.partition = "rsms-systemd-watchdog-" + std::to_string(getpid());
  rsms::dds::DdsParticipant participant(bus);
  rsms::health::HealthComponentOptions options;
  options.watchdogs.estimation_ping = {50ms, 200ms};
  options.watchdogs.stroke_period = 20ms;
  rsms::health::HealthComponent health(health_runtime.make_strand(), participant, options);
  rsms::platform::Strand estimation = main_runtime.make_strand();
  health.watch_strand("estimation", estimation);
  health.start();
  std::atomic<bool> release{false};
  std::thread main_thread([&] { main_runtime.run(10s); });
  std::thread health_thread([&] { health_runtime.run(10s); });

  const auto healthy = socket.receive_for(500ms);
  const auto hang_start = Clock::now();
  boost::asio::post(estimation, [&] {
    while (!release) std::this_thread::sleep_for(1ms);
  });
  const auto during = socket.receive_for(800ms);
  release = true;
  const auto after = socket.receive_for(500ms);
  main_runtime.stop();
  main_thread.join();
  health.stop([&] { health_runtime.stop(); });
  health_thread.join();

  for (const auto* part : {&healthy, &during, &after}) {
    for (const auto& m : *part) EXPECT_EQ(m.text, "WATCHDOG=1");
  }
  // Healthy: about one stroke every 20 ms (500 ms: ~25; the watchdog tick rounds the period up).
  EXPECT_GE(healthy.size(), 10u);
  // Hung: strokes only until the ping is past its fatal threshold (200 ms, a tick and a ping period of slack),
  // none after; systemd's watchdog would restart the service 1 s later.
  ASSERT_FALSE(during.empty());
  const auto last_stroke = std::chrono::duration<double, std::milli>(during.back().at - hang_start).count();
  std::printf("hung strand: last systemd stroke %.1f ms after the hang, %zu strokes in the 800 ms hung\n", last_stroke,
              during.size());
  EXPECT_LE(last_stroke, 200.0 + 10.0 + 50.0 + 40.0);
  EXPECT_LT(during.size(), healthy.size());
  // Answering again: the strokes resume.
  EXPECT_GE(after.size(), 5u);
}
