// Samples lost on the bus, end to end (issue 7 item 4). The acquisition and the estimation run as the real rsms
// processes on one computer of the lab network (tools/netlab: network namespaces, veths, a bridge), the health
// component (the subscribe path of `rsms health`) in this process on another. An nftables rule on the system's
// computer then drops a random share of the UDP packets it sends to the health computer: Fast DDS's reliable
// readers there report the samples the writers no longer have when their heartbeats say so (on_sample_lost), the
// health component publishes acquisition and estimation DEGRADED naming the writer and the count, and OK again a
// window after the loss stops.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "health/health_component.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/wait_until.hpp"
#include "tools/netlab/netns_lab.hpp"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using rsms::netlab::NetnsLab;
using rsms::test::wait_until;

namespace {

// The bus monitor's reason for samples lost (health/bus_monitor.cpp); the acquisition's window says "% of N samples
// lost (k missing ...)" of its own MISSING records.
constexpr const char* kLostOnTheBus = " samples lost on rsms/";

const std::vector<NetnsLab::Host> kHosts{{"system", "10.61.0.1"}, {"health", "10.61.0.5"}};

std::uint64_t counter(const rsms::HealthStatus& h, const std::string& name) {
  for (const auto& c : h.counters()) {
    if (c.name() == name) return c.value();
  }
  return 0;
}

// Every HealthStatus of acquisition and estimation (unit "") the health component wrote, with its time.
struct Heard {
  struct Entry {
    Clock::time_point at;
    std::string component, reason;
    rsms::health_state::HealthState state;
    std::uint64_t records, samples_lost;
  };
  mutable std::mutex mutex;
  std::vector<Entry> entries;

  void add(const rsms::HealthStatus& h) {
    const std::string component = h.component_name().to_string();
    if (h.unit_name().size() != 0 || (component != "acquisition" && component != "estimation")) return;
    const std::lock_guard lock(mutex);
    entries.push_back(
        {Clock::now(), component, h.reason().to_string(), h.state(), h.triggers(), counter(h, "samples_lost")});
  }
  std::optional<Entry> last(const std::string& component) const {
    const std::lock_guard lock(mutex);
    for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
      if (it->component == component) return *it;
    }
    return std::nullopt;
  }
  std::optional<Entry> first_after(const std::string& component, Clock::time_point from,
                                   const std::function<bool(const Entry&)>& wanted) const {
    const std::lock_guard lock(mutex);
    for (const auto& e : entries) {
      if (e.component == component && e.at >= from && wanted(e)) return e;
    }
    return std::nullopt;
  }
};

// Runs the runtime on a thread of its own; stopped and joined on every way out of the test.
struct RuntimeThread {
  explicit RuntimeThread(rsms::platform::Runtime& r) : runtime(r), thread([this] { runtime.run(60s); }) {}
  ~RuntimeThread() {
    runtime.stop();
    if (thread.joinable()) thread.join();
  }
  rsms::platform::Runtime& runtime;
  std::thread thread;
};

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// nft on `host` (through the lab's command line for it).
rsms::test::ProcessResult nft(const NetnsLab& lab, const std::string& host, const std::vector<std::string>& args) {
  return rsms::test::run_process(NetnsLab::exec_program(), lab.exec_args(host, "/usr/sbin/nft", args));
}

}  // namespace

TEST(BusLoss, SamplesLostToTheHealthComputerMakeItsComponentsDegradedNamingTheWriterThenOkAfterTheWindow) {
  RSMS_VERIFIES("LLR-HLT-011", "LLR-DDS-003", "HLR-FLT-001");
  if (const auto why = NetnsLab::unavailable_reason(); !why.empty()) GTEST_SKIP() << why;
  const NetnsLab lab("sl" + std::to_string(getpid()), kHosts);
  lab.enter("health");  // this process is the health computer from here on (no thread runs yet)

  const std::string domain = std::to_string(60 + (getpid() + 137) % 150);
  const std::string partition = "rsms-sample-lost-" + std::to_string(getpid());
  rsms::platform::Runtime runtime(1);
  rsms::dds::ParticipantOptions po;
  po.domain_id = std::stoi(domain);
  po.profile = "deployment";
  po.interfaces = {lab.address("health")};
  po.partition = partition;
  po.name = "rsms-health";
  rsms::dds::DdsParticipant participant(po);
  Heard heard;
  rsms::health::HealthComponentOptions options;
  options.window = 1000ms;
  rsms::health::HealthComponent health(runtime.make_strand(), participant, options,
                                       [&](const rsms::HealthStatus& h) { heard.add(h); });
  health.subscribe(participant);
  RuntimeThread loop(runtime);
  health.start();

  const auto on_system = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"--domain", domain, "--partition", partition});
    return std::make_unique<rsms::test::ChildProcess>(NetnsLab::exec_program(),
                                                      lab.exec_args("system", RSMS_CLI_PATH, args));
  };
  auto estimation = on_system({"estimation", "--role", "primary", "--duration", "40"});
  ASSERT_TRUE(estimation->wait_for_output("rsms estimation: primary on DDS domain", 10)) << estimation->output_so_far();
  // Two StereoCentroids readers: the estimation's and the health component's.
  auto acquisition =
      on_system({"acquisition", "--simulate", "--publish", "--wait-for-readers", "2", "--duration", "40"});

  const auto records = [&](const char* component) {
    const auto e = heard.last(component);
    return e ? e->records : 0;
  };
  ASSERT_TRUE(wait_until([&] { return records("acquisition") > 35 && records("estimation") > 35; }, 10s))
      << acquisition->output_so_far() << estimation->output_so_far();
  std::this_thread::sleep_for(1500ms);  // a window of clean data
  const auto acquisition_before = heard.last("acquisition");
  const auto estimation_before = heard.last("estimation");

  // The loss: half the UDP packets from the system's computer to the health computer's address (its
  // discovery multicast aside), DATA, heartbeats and repairs alike.
  ASSERT_EQ(nft(lab, "system", {"add", "table", "ip", "rsms_loss"}).exit_code, 0);
  ASSERT_EQ(nft(lab, "system", {"add", "chain", "ip", "rsms_loss", "out", "{ type filter hook output priority 0 ; }"})
                .exit_code,
            0);
  const auto loss_started = Clock::now();
  const auto rule = nft(lab, "system",
                        {"add", "rule", "ip", "rsms_loss", "out", "ip", "daddr", lab.address("health"), "meta",
                         "l4proto", "udp", "numgen", "random", "mod", "100", "<", "50", "counter", "drop"});
  ASSERT_EQ(rule.exit_code, 0) << rule.output;
  // Until both topics have reported a loss (the StereoCentroids writer keeps 4 times the history of the
  // BladeState one: fewer of its samples are gone before the repair), 2 s at least, 10 s at most.
  const auto lost = [&](const char* component) {
    const auto e = heard.last(component);
    return e && e->samples_lost > 0;
  };
  std::this_thread::sleep_for(2s);
  wait_until([&] { return lost("acquisition") && lost("estimation"); }, 8s);
  const auto listing = nft(lab, "system", {"list", "table", "ip", "rsms_loss"});
  ASSERT_EQ(nft(lab, "system", {"delete", "table", "ip", "rsms_loss"}).exit_code, 0);
  const auto loss_stopped = Clock::now();
  std::smatch m;
  static const std::regex kPackets("counter packets ([0-9]+)");
  const std::uint64_t dropped = std::regex_search(listing.output, m, kPackets) ? std::stoull(m[1]) : 0;

  // Back to OK a window (the hold of samples lost) after the last loss; a loss from just before the rule went
  // is reported at the writer's next heartbeat.
  const auto ok = [](const Heard::Entry& e) { return e.state == rsms::health_state::OK; };
  const bool recovered = wait_until(
      [&] {
        return heard.first_after("acquisition", loss_stopped, ok) && heard.first_after("estimation", loss_stopped, ok);
      },
      8s);
  std::this_thread::sleep_for(1500ms);  // and stays OK for more than a window
  const auto ended = Clock::now();
  estimation->signal(SIGTERM);
  acquisition->signal(SIGTERM);
  const auto acq = acquisition->wait(15);
  const auto est = estimation->wait(15);
  health.stop([&] { runtime.stop(); });
  loop.thread.join();
  EXPECT_EQ(acq.exit_code, 0) << acq.output;
  EXPECT_EQ(est.exit_code, 0) << est.output;

  std::printf("loss for %.0f ms: %llu packets to the health computer dropped\n", ms(loss_stopped - loss_started),
              static_cast<unsigned long long>(dropped));
  EXPECT_GT(dropped, 0u);
  for (const auto& before : {acquisition_before, estimation_before}) {  // nothing lost on a clean network
    ASSERT_TRUE(before.has_value());
    EXPECT_EQ(before->samples_lost, 0u) << before->component;
    EXPECT_EQ(before->reason.find(kLostOnTheBus), std::string::npos) << before->component << ": " << before->reason;
  }

  // Per topic: a DEGRADED HealthStatus of its component during the loss, the reason with the count (the same as
  // the component's samples_lost counter) and the writer by its participant name; OK once the loss has stopped.
  struct Expected {
    const char* component;
    const char* topic;
    const char* writer;
  };
  for (const Expected& x : {Expected{"acquisition", "rsms/StereoCentroids", "rsms-acquisition"},
                            Expected{"estimation", "rsms/BladeState", "rsms-estimation-primary"}}) {
    const std::regex reason(std::string("([0-9]+) samples lost on ") + x.topic + " \\(writer " + x.writer +
                            " \\([0-9a-f]{32}\\)\\)");
    std::uint64_t shown = 0;
    const auto degraded = heard.first_after(x.component, loss_started, [&](const Heard::Entry& e) {
      std::smatch found;
      if (e.state != rsms::health_state::DEGRADED || !std::regex_search(e.reason, found, reason)) return false;
      shown = std::stoull(found[1]);
      return shown == e.samples_lost;
    });
    ASSERT_TRUE(degraded.has_value()) << x.component << ": no DEGRADED naming " << x.writer << " with its count";
    EXPECT_LT(degraded->at, loss_stopped + 4s) << x.component;
    EXPECT_GT(shown, 0u);
    std::uint64_t total = 0;
    {
      const std::lock_guard lock(heard.mutex);
      for (const auto& e : heard.entries) {
        if (e.component == x.component && e.at < ended) total = std::max(total, e.samples_lost);
      }
    }
    const auto back = heard.first_after(x.component, loss_stopped, ok);
    ASSERT_TRUE(back.has_value()) << x.component << " not OK again after the loss";
    std::printf(
        "%s: DEGRADED %.0f ms after the loss started: \"%s\"; %llu samples lost in all; OK %.0f ms after "
        "it stopped\n",
        x.component, ms(degraded->at - loss_started), degraded->reason.c_str(), static_cast<unsigned long long>(total),
        ms(back->at - loss_stopped));
    // No loss on the bus reported again until the processes were stopped (a deadline missed or a record
    // MISSING at the acquisition on a loaded machine may be).
    const auto relapse = heard.first_after(x.component, back->at, [&](const Heard::Entry& e) {
      return e.at < ended && e.reason.find(kLostOnTheBus) != std::string::npos;
    });
    EXPECT_FALSE(relapse.has_value()) << x.component << ": " << (relapse ? relapse->reason : "");
  }
  EXPECT_TRUE(recovered);
}
