#pragma once
// Whether two participants carry data: a BladeState writer on one, a reader on the other, `count` samples.
#include <atomic>
#include <chrono>
#include <thread>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"

namespace rsms::test {

struct Delivery {
  int matched_readers = 0;  // the writer's, once matched (0: never matched within 10 s)
  int received = 0;
};

// Writes `count` BladeStates (seq 0..count-1) from `publisher` once the writer has matched a reader on
// `subscriber`, and waits (10 s at most in all) for them to arrive.
inline Delivery deliver_blade_states(rsms::dds::DdsParticipant& publisher, rsms::dds::DdsParticipant& subscriber,
                                     int count) {
  using namespace std::chrono_literals;
  std::atomic<int> received{0};
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> reader(subscriber, rsms::dds::kBladeStateTopic,
                                                            {[&](rsms::BladeState&&) { received.fetch_add(1); }, {}});
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> writer(publisher, rsms::dds::kBladeStateTopic);
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (writer.matched_readers() < 1 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(10ms);
  Delivery d{writer.matched_readers(), 0};
  if (d.matched_readers == 0) return d;
  rsms::BladeState s;
  for (int i = 0; i < count; ++i) {
    s.seq_no(static_cast<std::uint64_t>(i));
    if (!writer.write(s)) break;
  }
  while (received.load() < count && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(10ms);
  d.received = received.load();
  return d;
}

}  // namespace rsms::test
