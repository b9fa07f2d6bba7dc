// The bounded queue of one browser (tools/view/client_queue.hpp).
#include "tools/view/client_queue.hpp"

#include <gtest/gtest.h>

#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::view::ClientQueue;

ClientQueue::Message text(const std::string& s) { return std::make_shared<const std::string>(s); }

TEST(ViewClientQueue, AFullQueueDropsTheOldestAndCountsIt) {
  RSMS_VERIFIES("LLR-VIEW-003");
  ClientQueue q(3);
  for (int i = 1; i <= 5; ++i) q.push(text(std::to_string(i)));
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.pushed(), 5u);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(*q.pop(), "3");  // 1 and 2 were dropped: the newest state is kept
  EXPECT_EQ(*q.pop(), "4");
  q.push(text("6"));
  EXPECT_EQ(q.dropped(), 2u);  // room again: nothing dropped
  EXPECT_EQ(*q.pop(), "5");
  EXPECT_EQ(*q.pop(), "6");
  EXPECT_EQ(q.pop(), nullptr);
  // However many arrive, it never holds more than its bound.
  for (int i = 0; i < 10000; ++i) q.push(text("x"));
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.dropped(), 2u + 10000u - 3u);
  EXPECT_THROW(ClientQueue(0), std::invalid_argument);
}

}  // namespace
