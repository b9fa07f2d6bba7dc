#pragma once
// The Asio runtime of an RSMS process: one io_context, run by a small pool of threads; each component owns a
// strand of it (work posted to a strand never runs concurrently with other work of that strand); SIGINT and
// SIGTERM end the run cleanly. DDS listener callbacks only post to a strand (ARCHITECTURE §3).
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/strand.hpp>

#include <chrono>
#include <functional>
#include <optional>
#include <thread>
#include <vector>

namespace rsms::platform {

using Strand = boost::asio::strand<boost::asio::io_context::executor_type>;

class Runtime {
 public:
  // `threads`: how many threads run the io_context (>= 1); components are serialised by their strands.
  explicit Runtime(int threads = 1);
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  boost::asio::io_context& context() { return context_; }
  Strand make_strand() { return boost::asio::make_strand(context_); }

  // Calls `on_signal(signal number)` on the io_context at the first SIGINT or SIGTERM. The handler decides
  // how to wind down (typically: stop the components, then stop()).
  void on_termination_signal(std::function<void(int)> on_signal);

  // Runs until stop() is called (or the work runs out), or at most `limit` when given; returns why it ended.
  enum class Ended { kStopped, kTimeLimit };
  Ended run(std::optional<std::chrono::steady_clock::duration> limit = std::nullopt);

  // Ends run() from any thread; handlers already running finish first.
  void stop() { context_.stop(); }

 private:
  int threads_;
  boost::asio::io_context context_;
  boost::asio::signal_set signals_;
};

}  // namespace rsms::platform
