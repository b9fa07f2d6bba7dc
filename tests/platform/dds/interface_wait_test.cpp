// A deployment participant whose link is down when it is created (LLR-DDS-008): Fast DDS 2.9 would drop the
// whitelisted interface and stay deaf after the link comes back (the fault campaign found it: an estimation
// process restarted during a network partition never published again). The participant waits for the link
// and, once it is up, carries data. On a computer of the netns lab (tools/netlab): root only, skipped
// otherwise. A binary of its own: the test moves its process onto the lab's computer while it still has a
// single thread.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "platform/dds/interface_state.hpp"
#include "platform/dds/participant.hpp"
#include "tests/platform/dds/blade_state_delivery.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tools/netlab/netns_lab.hpp"

using namespace std::chrono_literals;

TEST(InterfaceWait, ADeploymentParticipantWaitsForItsLinkAndIsHeardOnceItIsUp) {
  RSMS_VERIFIES("LLR-DDS-008", "HLR-FLT-001");
  EXPECT_EQ(rsms::dds::interface_state("127.0.0.1"), rsms::dds::InterfaceState::kRunning);
  EXPECT_EQ(rsms::dds::interface_state("10.255.254.253"), rsms::dds::InterfaceState::kAbsent);
  const std::string why = rsms::netlab::NetnsLab::unavailable_reason();
  if (!why.empty()) GTEST_SKIP() << why;
  rsms::netlab::NetnsLab lab("ifw" + std::to_string(getpid()), {{"node", "10.61.0.9"}});
  lab.set_link("node", false);
  lab.enter("node");
  EXPECT_EQ(rsms::dds::interface_state("10.61.0.9"), rsms::dds::InterfaceState::kDown);

  // The cable goes in 400 ms after the participant starts to be created.
  std::thread plug([&] {
    std::this_thread::sleep_for(400ms);
    lab.set_link("node", true);
  });
  rsms::dds::ParticipantOptions options;
  options.domain_id = 7;  // alone on this computer's network: no other test can hear it
  options.profile = "deployment";
  options.interfaces = {"10.61.0.9"};
  options.name = "rsms-interface-wait-pub";
  const auto start = std::chrono::steady_clock::now();
  auto publisher = std::make_unique<rsms::dds::DdsParticipant>(options);
  const auto waited = std::chrono::steady_clock::now() - start;
  plug.join();
  EXPECT_GE(waited, 350ms) << "created before the link was up";
  EXPECT_EQ(rsms::dds::interface_state("10.61.0.9"), rsms::dds::InterfaceState::kRunning);

  // It is heard: a second participant on the same computer takes its samples over the interface.
  options.name = "rsms-interface-wait-sub";
  {
    rsms::dds::DdsParticipant subscriber(options);
    const auto delivery = rsms::test::deliver_blade_states(*publisher, subscriber, 5);
    ASSERT_EQ(delivery.matched_readers, 1) << "the participant created while the link was down is deaf";
    EXPECT_EQ(delivery.received, 5);
  }
  publisher.reset();
}
