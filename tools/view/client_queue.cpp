#include "tools/view/client_queue.hpp"

#include <stdexcept>
#include <utility>

namespace rsms::view {

ClientQueue::ClientQueue(std::size_t bound) : bound_(bound) {
  if (bound < 1) throw std::invalid_argument("ClientQueue: the bound must be at least 1 (got 0)");
}

void ClientQueue::push(Message message) {
  ++pushed_;
  if (waiting_.size() >= bound_) {
    waiting_.pop_front();
    ++dropped_;
  }
  waiting_.push_back(std::move(message));
}

ClientQueue::Message ClientQueue::pop() {
  if (waiting_.empty()) return nullptr;
  Message m = std::move(waiting_.front());
  waiting_.pop_front();
  return m;
}

}  // namespace rsms::view
