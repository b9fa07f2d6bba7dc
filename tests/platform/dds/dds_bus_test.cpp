// The DDS glue on a real Fast DDS bus: two participants in this process on a domain and partition of their
// own (so parallel test processes do not hear each other), loopback UDP only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using rsms::dds::BusEvent;

namespace {

rsms::dds::ParticipantOptions test_options(const char* name) {
  rsms::dds::ParticipantOptions options;
  options.domain_id = 60 + static_cast<int>(getpid() % 150);
  options.partition = "rsms-test-" + std::to_string(getpid());
  options.name = name;
  return options;
}

// Collects what a reader hands over, and lets the test wait for a condition with a bound.
struct Inbox {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<rsms::BladeState> samples;
  std::vector<BusEvent> events;

  rsms::dds::TypedReader<rsms::BladeStatePubSubType>::Handlers handlers() {
    return {[this](rsms::BladeState&& s) {
              const std::lock_guard lock(mutex);
              samples.push_back(std::move(s));
              changed.notify_all();
            },
            [this](const BusEvent& e) {
              const std::lock_guard lock(mutex);
              events.push_back(e);
              changed.notify_all();
            }};
  }
  template <typename Predicate>
  bool wait_for(Predicate done, std::chrono::milliseconds bound = 5000ms) {
    std::unique_lock lock(mutex);
    return changed.wait_for(lock, bound, [&] { return done(); });
  }
  bool has_event(BusEvent::Kind kind) {
    for (const auto& e : events) {
      if (e.kind == kind) return true;
    }
    return false;
  }
};

rsms::BladeState state(std::uint64_t seq, double flap) {
  rsms::BladeState s;
  s.blade_id(2);
  s.seq_no(seq);
  s.flap_deg(flap);
  s.status(rsms::sample_status::VALID);
  return s;
}

template <typename Writer, typename Reader>
bool wait_matched(Writer& writer, Reader& reader, int writers = 1) {
  for (int i = 0; i < 500; ++i) {
    if (writer.matched_readers() >= 1 && reader.matched_writers() >= writers) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

}  // namespace

TEST(DdsBus, DefaultProfileIsLoopbackUdpOnly) {
  RSMS_VERIFIES("LLR-DDS-001");
  rsms::dds::DdsParticipant participant(test_options("profile-check"));
  const auto qos = participant.participant()->get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  const auto udp =
      std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(qos.transport().user_transports[0]);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
}

TEST(DdsBus, MissingProfilesFileIsRefusedWithItsName) {
  RSMS_VERIFIES("LLR-DDS-001");
  auto options = test_options("bad-file");
  options.profiles_file = "/nonexistent/rsms_profiles.xml";
  try {
    rsms::dds::DdsParticipant participant(options);
    FAIL() << "a missing profiles file was accepted";
  } catch (const rsms::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rsms_profiles.xml"), std::string::npos) << e.what();
  }
}

TEST(DdsBus, BladeStateArrivesWholeAtAnotherParticipant) {
  RSMS_VERIFIES("LLR-DDS-002");
  rsms::dds::DdsParticipant writer_side(test_options("writer"));
  rsms::dds::DdsParticipant reader_side(test_options("reader"));
  Inbox inbox;
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> reader(reader_side, rsms::dds::kBladeStateTopic, inbox.handlers());
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> writer(writer_side, rsms::dds::kBladeStateTopic, 10);
  ASSERT_TRUE(wait_matched(writer, reader));
  for (std::uint64_t i = 0; i < 20; ++i) ASSERT_TRUE(writer.write(state(i, 0.5 * static_cast<double>(i))));
  ASSERT_TRUE(inbox.wait_for([&] { return inbox.samples.size() >= 20; })) << inbox.samples.size();
  for (std::uint64_t i = 0; i < 20; ++i) {
    EXPECT_EQ(inbox.samples[i].seq_no(), i);
    EXPECT_EQ(inbox.samples[i].flap_deg(), 0.5 * static_cast<double>(i));
  }
}

TEST(DdsBus, SilenceBecomesADeadlineMissedEvent) {
  RSMS_VERIFIES("LLR-DDS-003");
  rsms::dds::DdsParticipant writer_side(test_options("writer"));
  rsms::dds::DdsParticipant reader_side(test_options("reader"));
  Inbox inbox;
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> reader(reader_side, rsms::dds::kBladeStateTopic, inbox.handlers());
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> writer(writer_side, rsms::dds::kBladeStateTopic, 10);
  ASSERT_TRUE(wait_matched(writer, reader));
  ASSERT_TRUE(writer.write(state(1, 1.0)));
  // Nothing more is written: the 57 ms deadline must be reported, naming the instance.
  ASSERT_TRUE(inbox.wait_for([&] { return inbox.has_event(BusEvent::Kind::kDeadlineMissed); }));
  const std::lock_guard lock(inbox.mutex);
  for (const auto& e : inbox.events) {
    if (e.kind == BusEvent::Kind::kDeadlineMissed) {
      EXPECT_EQ(e.topic, "rsms/BladeState");
      EXPECT_FALSE(e.writer.empty());
    }
  }
}

TEST(DdsBus, ExclusiveOwnershipDeliversTheStrongestWriterAndFailsOver) {
  RSMS_VERIFIES("LLR-DDS-004");
  rsms::dds::DdsParticipant backup_side(test_options("backup"));
  rsms::dds::DdsParticipant reader_side(test_options("reader"));
  Inbox inbox;
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> reader(reader_side, rsms::dds::kBladeStateTopic, inbox.handlers());
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> backup(backup_side, rsms::dds::kBladeStateTopic, 10);
  {
    rsms::dds::DdsParticipant primary_side(test_options("primary"));
    rsms::dds::TypedWriter<rsms::BladeStatePubSubType> primary(primary_side, rsms::dds::kBladeStateTopic, 20);
    ASSERT_TRUE(wait_matched(primary, reader, 2));
    ASSERT_TRUE(wait_matched(backup, reader, 2));
    // Both write every sample (a hot backup); the primary's flap is +1, the backup's -1.
    for (std::uint64_t i = 0; i < 20; ++i) {
      ASSERT_TRUE(primary.write(state(i, +1.0)));
      ASSERT_TRUE(backup.write(state(i, -1.0)));
      std::this_thread::sleep_for(5ms);
    }
    ASSERT_TRUE(inbox.wait_for([&] { return inbox.samples.size() >= 15; }));
    const std::lock_guard lock(inbox.mutex);
    int from_backup_while_primary_alive = 0;
    for (std::size_t i = 2; i < inbox.samples.size(); ++i) {  // the first may precede ownership resolution
      if (inbox.samples[i].flap_deg() < 0) ++from_backup_while_primary_alive;
    }
    EXPECT_EQ(from_backup_while_primary_alive, 0);
  }  // the primary goes away
  const std::size_t before = inbox.samples.size();
  bool backup_delivered = false;
  for (std::uint64_t i = 100; i < 300 && !backup_delivered; ++i) {
    backup.write(state(i, -1.0));
    backup_delivered =
        inbox.wait_for([&] { return inbox.samples.size() > before && inbox.samples.back().flap_deg() < 0; }, 20ms);
  }
  EXPECT_TRUE(backup_delivered) << "the backup's stream never reached the reader after the primary left";
}
