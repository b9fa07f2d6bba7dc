// Participant profile selection without recompiling (issue 6): the deployment profile with the interfaces
// named at run time (here 127.0.0.1, named explicitly, so nothing leaves the host), by option and by
// environment; unknown profile names and interfaces with the loopback profile are refused, naming them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "tests/platform/dds/blade_state_delivery.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace std::chrono_literals;

rsms::dds::ParticipantOptions test_options(const char* name) {
  rsms::dds::ParticipantOptions options;
  options.domain_id = 60 + static_cast<int>((getpid() + 7) % 150);
  options.partition = "rsms-profile-test-" + std::to_string(getpid());
  options.name = name;
  return options;
}

// The participant's only transport: UDPv4 whitelisting exactly `address`.
void expect_udp_on(rsms::dds::DdsParticipant& p, const std::string& address) {
  const auto& transport = p.participant()->get_qos().transport();
  EXPECT_FALSE(transport.use_builtin_transports);
  ASSERT_EQ(transport.user_transports.size(), 1U);
  const auto udp =
      std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(transport.user_transports[0]);
  ASSERT_NE(udp, nullptr);
  ASSERT_EQ(udp->interfaceWhiteList.size(), 1U);
  EXPECT_EQ(udp->interfaceWhiteList[0], address);
}

// An environment variable set for one scope.
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;
  const char* name_;
};

TEST(ParticipantProfile, DeploymentTakesTheNamedInterfaceAndCarriesData) {
  RSMS_VERIFIES("LLR-DDS-006");
  auto options = test_options("rsms-deploy-pub");
  options.profile = "deployment";
  options.interfaces = {"127.0.0.1"};
  options.initial_peers = {"127.0.0.1"};
  rsms::dds::DdsParticipant publisher(options);
  EXPECT_EQ(publisher.profile(), rsms::dds::kDeploymentProfile);
  expect_udp_on(publisher, "127.0.0.1");
  EXPECT_GE(publisher.participant()->get_qos().wire_protocol().builtin.initialPeersList.size(), 10U);

  options.name = "rsms-deploy-sub";
  rsms::dds::DdsParticipant subscriber(options);
  const auto delivery = rsms::test::deliver_blade_states(publisher, subscriber, 5);
  ASSERT_EQ(delivery.matched_readers, 1);
  EXPECT_EQ(delivery.received, 5);
}

TEST(ParticipantProfile, SelectedByEnvironmentWithoutRecompiling) {
  RSMS_VERIFIES("LLR-DDS-006");
  const ScopedEnv profile("RSMS_DDS_PROFILE", "deployment");
  const ScopedEnv interfaces("RSMS_DDS_INTERFACES", " 127.0.0.1 ");
  rsms::dds::DdsParticipant p(test_options("rsms-deploy-env"));
  EXPECT_EQ(p.profile(), rsms::dds::kDeploymentProfile);
  expect_udp_on(p, "127.0.0.1");
}

TEST(ParticipantProfile, DefaultStaysOnLoopback) {
  RSMS_VERIFIES("LLR-DDS-006");
  rsms::dds::DdsParticipant p(test_options("rsms-default"));
  EXPECT_EQ(p.profile(), rsms::dds::kLoopbackProfile);
}

TEST(ParticipantProfile, UnknownProfileAndMisuseAreRefusedNamingThem) {
  RSMS_VERIFIES("LLR-DDS-006", "LLR-DDS-008");
  auto options = test_options("rsms-unknown");
  options.profile = "rsms.participant.nowhere";
  try {
    rsms::dds::DdsParticipant p(options);
    FAIL() << "an unknown profile was accepted";
  } catch (const rsms::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("rsms.participant.nowhere"), std::string::npos) << e.what();
  }
  {
    const ScopedEnv profile("RSMS_DDS_PROFILE", "flight-test-typo");
    EXPECT_THROW(
        {
          try {
            rsms::dds::DdsParticipant p(test_options("rsms-unknown-env"));
          } catch (const rsms::dds::DdsError& e) {
            EXPECT_NE(std::string(e.what()).find("flight-test-typo"), std::string::npos) << e.what();
            throw;
          }
        },
        rsms::dds::DdsError);
  }
  options.profile = "loopback";
  options.interfaces = {"10.61.0.1"};
  EXPECT_THROW(rsms::dds::DdsParticipant p(options), rsms::dds::DdsError);  // would leave the loopback
  options.profile = "deployment";
  options.interfaces = {"eth0"};
  try {
    rsms::dds::DdsParticipant p(options);
    FAIL() << "an interface that is not an IPv4 address was accepted";
  } catch (const rsms::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("eth0"), std::string::npos) << e.what();
  }
  // An address no interface of this host has: refused at once (Fast DDS alone would make a deaf participant).
  options.interfaces = {"10.255.254.253"};
  try {
    rsms::dds::DdsParticipant p(options);
    FAIL() << "an address of no interface was accepted";
  } catch (const rsms::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("10.255.254.253 (RSMS_DDS_INTERFACES) is not an address of this host"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace

TEST(ParticipantProfile, DiscoveryServersMakeTheParticipantAClientOrAreRefusedNamingThem) {
  RSMS_VERIFIES("LLR-DDS-007");
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  auto options = test_options("rsms-ds-client");
  options.profile = "deployment";
  options.interfaces = {"127.0.0.1"};
  options.discovery_servers = "127.0.0.1:11811;127.0.0.1:11812";
  {
    rsms::dds::DdsParticipant p(options);
    const auto& discovery = p.participant()->get_qos().wire_protocol().builtin.discovery_config;
    EXPECT_EQ(discovery.discoveryProtocol, DiscoveryProtocol_t::CLIENT);
    ASSERT_EQ(discovery.m_DiscoveryServers.size(), 2U);
    EXPECT_EQ(discovery.m_DiscoveryServers.front().metatrafficUnicastLocatorList.begin()->port, 11811U);
  }
  {
    const ScopedEnv servers("RSMS_DDS_DISCOVERY_SERVER", "127.0.0.1:11811");
    options.discovery_servers.clear();
    rsms::dds::DdsParticipant p(options);
    EXPECT_EQ(p.participant()->get_qos().wire_protocol().builtin.discovery_config.discoveryProtocol,
              DiscoveryProtocol_t::CLIENT);
  }
  options.discovery_servers = "not-an-address:port";
  try {
    rsms::dds::DdsParticipant p(options);
    FAIL() << "a malformed server list was accepted";
  } catch (const rsms::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("not-an-address:port"), std::string::npos) << e.what();
  }
  auto loopback = test_options("rsms-ds-loopback");
  loopback.discovery_servers = "127.0.0.1:11811";
  EXPECT_THROW(rsms::dds::DdsParticipant p(loopback), rsms::dds::DdsError);
  // Without servers the participant keeps multicast (SIMPLE) discovery.
  rsms::dds::DdsParticipant simple(test_options("rsms-ds-none"));
  EXPECT_EQ(simple.participant()->get_qos().wire_protocol().builtin.discovery_config.discoveryProtocol,
            DiscoveryProtocol_t::SIMPLE);
}
