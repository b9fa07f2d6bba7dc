// The rotor-state component on a real DDS bus: BladeState from another participant in, one RotorState per
// BladeState out to a subscriber, processed on the component's strand of a running io_context.
#include "components/rotor_state/rotor_state_component.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "components/rotor_state/rotor_state_config.hpp"
#include "tests/components/rotor_state/blade_state_stream.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
namespace rt = rsms::rotor_state::testing;

namespace {

rsms::dds::ParticipantOptions options(const char* name) {
  rsms::dds::ParticipantOptions o;
  o.domain_id = 60 + static_cast<int>((getpid() + 71) % 150);
  o.partition = "rsms-rotor-state-" + std::to_string(getpid());
  o.name = name;
  return o;
}

}  // namespace

TEST(RotorStateComponent, BladeStatesFromTheBusBecomeRotorStatesOnTheBus) {
  RSMS_VERIFIES("LLR-ROT-041", "HLR-RSF-001");
  using namespace rsms::rotor_state;
  const RotorStateConfig config;
  rsms::platform::Runtime runtime(1);
  rsms::dds::DdsParticipant rotor_side(options("rotor-state"));
  RotorStateComponent component(runtime.make_strand(), rotor_side,
                                RotorStateStage(config.filter_parameters(), config.stage_options(5, 0)));
  component.subscribe_to_blade_states(rotor_side);

  rsms::dds::DdsParticipant consumer(options("rsf-computer"));
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<rsms::RotorState> states;
  rsms::dds::TypedReader<rsms::RotorStatePubSubType> reader(consumer, rsms::dds::kRotorStateTopic,
                                                            {[&](rsms::RotorState&& s) {
                                                               const std::lock_guard lock(mutex);
                                                               states.push_back(std::move(s));
                                                               changed.notify_all();
                                                             },
                                                             {}});
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> estimation(consumer, rsms::dds::kBladeStateTopic, 20);
  std::thread io([&] { runtime.run(30s); });

  // Discovery completes on each side at its own time (VOLATILE: a state written before the reader is known is gone
  // for good). Warm up with MISSING BladeStates, which leave the filter untouched, until one comes back.
  rt::Flight flight;
  std::mt19937_64 rng(31);
  bool warm = false;
  for (int i = 0; i < 200 && !warm; ++i) {
    rsms::BladeState probe = rt::missing(rt::blade_state_at(flight, 0, rng));
    probe.trigger_time_ns(-1'000'000'000LL + i);  // before the flight: the filter's time never runs ahead of it
    probe.seq_no(100000 + static_cast<std::uint64_t>(i));
    estimation.write(probe);
    std::unique_lock lock(mutex);
    warm = changed.wait_for(lock, 50ms, [&] { return !states.empty(); });
  }
  ASSERT_TRUE(warm) << "no RotorState came back from the component";
  std::this_thread::sleep_for(100ms);
  {
    const std::lock_guard lock(mutex);
    states.clear();
  }
  const int count = 7 * 10;
  for (int j = 0; j < count; ++j) {
    estimation.write(rt::blade_state_at(flight, j, rng));
    std::this_thread::sleep_for(1ms);  // the writer's history (KEEP_LAST 8) must not overrun the strand
  }
  {
    std::unique_lock lock(mutex);
    EXPECT_TRUE(changed.wait_for(lock, 10s, [&] { return states.size() >= static_cast<std::size_t>(count); }))
        << states.size() << " RotorStates";
  }
  runtime.stop();
  io.join();

  ASSERT_EQ(states.size(), static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(states[i].seq_no(), i);
    EXPECT_EQ(states[i].estimate(), rsms::rotor_estimate::SINGLE_BLADE_ESTIMATE);
    EXPECT_GT(states[i].host_latency_ns(), 0);
    EXPECT_GT(states[i].trigger_utc_ns(), 1'700'000'000'000'000'000LL);  // a UTC of this century, from the clock
  }
  const rsms::RotorState& last = states.back();
  EXPECT_EQ(last.status(), rsms::sample_status::VALID) << last.reason();
  EXPECT_LT(std::abs(last.flap().cyclic_cos()[0].value_deg() + 1.5), 4.0 * last.flap().cyclic_cos()[0].sigma_deg());
  EXPECT_GE(component.written(), static_cast<std::uint64_t>(count));
}
