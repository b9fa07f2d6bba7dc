#pragma once
// The scaffolding of the long-running commands on the virtual rig (`rsms run`, `rsms campaign`), in one place:
// the rig starts after DDS discovery has settled (subscribers already on the bus must match the new participant
// first, or they lose the VOLATILE samples written before), memory is probed 10 s into the run (pools, DDS
// histories and buffers at their working size) so that growth shows a leak, the run ends after its duration or
// on SIGINT/SIGTERM, and every way of ending goes through one finish(). Header-only: two commands use it.
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <utility>

#include "platform/runtime/runtime.hpp"
#include "tools/run/process_memory.hpp"

namespace rsms::cli {

class RunSession {
 public:
  struct Hooks {
    std::function<void()> start;               // discovery has settled: start the rig (on the runtime's thread)
    std::function<void(bool started)> finish;  // once: stop the chain, then runtime.stop() (started: start ran)
  };

  // `duration_s` 0: until a signal. The hooks run on the runtime's io_context.
  RunSession(platform::Runtime& runtime, std::chrono::milliseconds settle, double duration_s, Hooks hooks);

  // Runs the runtime until a hook stops it: settle, start, the memory probe, the end timer and the signals.
  void run();
  // Ends the run (the end timer and the signals call it); a second call does nothing.
  void finish();
  bool finishing() const { return finishing_; }

  // RSS and peak 10 s after the start (rss_kb -1 when the run was shorter).
  const tools::ProcessMemory& memory_after_10s() const { return memory_warm_; }

 private:
  platform::Runtime& runtime_;
  std::chrono::milliseconds settle_;
  double duration_s_;
  Hooks hooks_;
  boost::asio::steady_timer settle_timer_, warm_timer_, end_timer_;
  tools::ProcessMemory memory_warm_;
  bool started_ = false;
  bool finishing_ = false;
};

// RSS growth from 10 s into the run to `end`, kB; 0 when the run was shorter than 10 s (nothing measured).
inline long rss_growth_kb(const tools::ProcessMemory& after_10s, const tools::ProcessMemory& end) {
  return after_10s.rss_kb > 0 ? end.rss_kb - after_10s.rss_kb : 0;
}

inline RunSession::RunSession(platform::Runtime& runtime, std::chrono::milliseconds settle, double duration_s,
                              Hooks hooks)
    : runtime_(runtime),
      settle_(settle),
      duration_s_(duration_s),
      hooks_(std::move(hooks)),
      settle_timer_(runtime.context()),
      warm_timer_(runtime.context()),
      end_timer_(runtime.context()) {}

inline void RunSession::run() {
  settle_timer_.expires_after(settle_);
  settle_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || finishing_) return;
    started_ = true;
    hooks_.start();
    warm_timer_.expires_after(std::chrono::seconds(10));
    warm_timer_.async_wait([this](const boost::system::error_code& e) {
      if (!e) memory_warm_ = tools::read_process_memory();
    });
    if (duration_s_ > 0) {
      end_timer_.expires_after(std::chrono::milliseconds(static_cast<std::int64_t>(duration_s_ * 1000)));
      end_timer_.async_wait([this](const boost::system::error_code& e) {
        if (!e) finish();
      });
    }
  });
  runtime_.on_termination_signal([this](int) { finish(); });
  runtime_.run();
}

inline void RunSession::finish() {
  if (finishing_) return;
  finishing_ = true;
  settle_timer_.cancel();
  end_timer_.cancel();
  warm_timer_.cancel();  // memory "after 10 s" is that of a running chain, not of one draining
  hooks_.finish(started_);
}

}  // namespace rsms::cli
