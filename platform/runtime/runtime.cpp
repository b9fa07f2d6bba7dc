#include "platform/runtime/runtime.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/steady_timer.hpp>

#include <csignal>
#include <memory>
#include <stdexcept>

namespace rsms::platform {

Runtime::Runtime(int threads) : threads_(threads), context_(threads), signals_(context_) {
  if (threads < 1) throw std::invalid_argument("Runtime needs at least one thread");
}

Runtime::~Runtime() {
  boost::system::error_code ignored;
  signals_.cancel(ignored);
}

void Runtime::on_termination_signal(std::function<void(int)> on_signal) {
  signals_.add(SIGINT);
  signals_.add(SIGTERM);
  signals_.async_wait([handler = std::move(on_signal)](const boost::system::error_code& error, int signal_number) {
    if (!error) handler(signal_number);
  });
}

Runtime::Ended Runtime::run(std::optional<std::chrono::steady_clock::duration> limit) {
  // The guard keeps the context alive while components wait for data; stop() or the time limit ends it.
  auto guard = boost::asio::make_work_guard(context_);
  // Shared, not on the stack: a cancelled wait may still be delivered after this run() returned.
  auto timed_out = std::make_shared<bool>(false);
  boost::asio::steady_timer limit_timer(context_);
  if (limit) {
    limit_timer.expires_after(*limit);
    limit_timer.async_wait([timed_out, context = &context_](const boost::system::error_code& error) {
      if (!error) {
        *timed_out = true;
        context->stop();
      }
    });
  }
  std::vector<std::thread> pool;
  for (int i = 1; i < threads_; ++i) pool.emplace_back([this] { context_.run(); });
  context_.run();
  for (auto& t : pool) t.join();
  return *timed_out ? Ended::kTimeLimit : Ended::kStopped;
}

}  // namespace rsms::platform
