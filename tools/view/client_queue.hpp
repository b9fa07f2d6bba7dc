#pragma once
// The bounded queue of messages waiting for one browser of `rsms view`.
//
// Why bounded, dropping the oldest: a browser that reads slowly (or never, or is gone without a FIN) must cost
// the server only this queue, never memory without bound and never a stall of the others. For a live view the
// newest state matters most, so the oldest waiting message is the one dropped; every drop is counted and the
// count is shown (in the data every browser receives), so that a gap in a chart is explained.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace rsms::view {

class ClientQueue {
 public:
  using Message = std::shared_ptr<const std::string>;  // shared: one text for every browser

  // `bound`: how many messages may wait (>= 1). The message being written is not counted: it has left.
  explicit ClientQueue(std::size_t bound);

  // Adds `message`; when `bound` already wait, the oldest is dropped and counted first.
  void push(Message message);
  // The oldest waiting message, taken out; nullptr when none waits.
  Message pop();

  std::size_t size() const { return waiting_.size(); }
  std::size_t bound() const { return bound_; }
  std::uint64_t pushed() const { return pushed_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::size_t bound_;
  std::deque<Message> waiting_;
  std::uint64_t pushed_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace rsms::view
