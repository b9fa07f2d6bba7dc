// The ordered pipeline under reprocessing: results come back in push order whatever the workers' timing,
// memory stays bounded, and an exception anywhere stops everything and reaches the caller.
#include "tools/recording/ordered_batch_pipeline.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <stdexcept>
#include <thread>

#include "tests/support/requirement_tag.hpp"

namespace rec = rsms::recording;
using Pipeline = rec::OrderedBatchPipeline<int, int>;

TEST(OrderedBatchPipeline, ResultsComeBackInPushOrderWhateverTheWorkersTiming) {
  RSMS_VERIFIES("LLR-REC-013");
  for (const unsigned workers : {1u, 2u, 5u}) {
    std::vector<int> consumed;
    std::atomic<int> alive{0}, most_alive{0};
    Pipeline::run(
        [](const Pipeline::Push& push) {
          for (int i = 0; i < 300; ++i) {
            if (!push(int{i})) return;
          }
        },
        [&](int&& item) {
          const int now = ++alive;
          for (int seen = most_alive.load(); now > seen && !most_alive.compare_exchange_weak(seen, now);) {
          }
          // Uneven work: later items often finish before earlier ones.
          std::this_thread::sleep_for(std::chrono::microseconds((item * 7919) % 13 * 20));
          --alive;
          return item * 3;
        },
        [&](int&& result) { consumed.push_back(result); }, workers, 4);
    ASSERT_EQ(consumed.size(), 300u) << workers << " workers";
    for (int i = 0; i < 300; ++i) ASSERT_EQ(consumed[static_cast<std::size_t>(i)], 3 * i) << workers << " workers";
    EXPECT_LE(most_alive.load(), static_cast<int>(workers));
  }
}

TEST(OrderedBatchPipeline, KeepsAtMostTwiceTheInFlightBoundBetweenProducerAndConsumer) {
  RSMS_VERIFIES("LLR-REC-013");
  std::atomic<int> pushed{0}, consumed{0}, most_ahead{0};
  Pipeline::run(
      [&](const Pipeline::Push& push) {
        for (int i = 0; i < 200; ++i) {
          if (!push(int{i})) return;
          const int ahead = ++pushed - consumed.load();
          for (int seen = most_ahead.load(); ahead > seen && !most_ahead.compare_exchange_weak(seen, ahead);) {
          }
        }
      },
      [](int&& item) { return item; },
      [&](int&&) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));  // a slow consumer
        ++consumed;
      },
      3, 4);
  EXPECT_EQ(consumed.load(), 200);
  // 4 waiting + 4 in flight, plus the one the consumer holds.
  EXPECT_LE(most_ahead.load(), 9);
}

TEST(OrderedBatchPipeline, AnExceptionInAnyStageStopsTheRestAndReachesTheCaller) {
  RSMS_VERIFIES("LLR-REC-013");
  const auto produce_many = [](const Pipeline::Push& push) {
    for (int i = 0; i < 100000; ++i) {
      if (!push(int{i})) return;
    }
  };
  const auto identity = [](int&& item) { return item; };
  const auto nothing = [](int&&) {};
  EXPECT_THROW(
      Pipeline::run([](const Pipeline::Push&) { throw std::runtime_error("producer"); }, identity, nothing, 2, 4),
      std::runtime_error);
  EXPECT_THROW(Pipeline::run(
                   produce_many,
                   [](int&& item) {
                     if (item == 50) throw std::runtime_error("worker");
                     return item;
                   },
                   nothing, 2, 4),
               std::runtime_error);
  int consumed = 0;
  try {
    Pipeline::run(
        produce_many, identity,
        [&](int&& item) {
          ++consumed;
          if (item == 10) throw std::runtime_error("consumer");
        },
        2, 4);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "consumer");
  }
  EXPECT_EQ(consumed, 11);  // nothing after the throw
  // Nothing to do is not an error.
  int none = 0;
  Pipeline::run([](const Pipeline::Push&) {}, identity, [&](int&&) { ++none; }, 2, 4);
  EXPECT_EQ(none, 0);
}
