#pragma once
// HealthThread: an io_context of its own for the health component of a one-process chain (`rsms run`,
// `rsms campaign`), run on a thread of its own. A component that hangs hangs the thread of its strand; with
// health on the same single thread the health loop would hang with it and report nothing (health/docs/README.md,
// "For rsms run"). Pings and their answers cross between the contexts through the strands.
#include <boost/asio/executor_work_guard.hpp>

#include <thread>

#include "health/health_component.hpp"
#include "platform/runtime/runtime.hpp"
#include "tools/run/simulated_acquisition.hpp"

namespace rsms::tools {

class HealthThread {
 public:
  HealthThread();   // the thread runs at once (kept alive by a work guard until stop())
  ~HealthThread();  // stop()
  HealthThread(const HealthThread&) = delete;
  HealthThread& operator=(const HealthThread&) = delete;

  platform::Strand make_strand() { return runtime_.make_strand(); }
  // Stops the context and joins the thread; afterwards no handler of health runs (safe to destroy it).
  void stop();

 private:
  platform::Runtime runtime_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  std::thread thread_;
};

// Before health.start(): the watchdogs of a one-process chain on the virtual rig. Pings the acquisition's strand
// and the estimation's (when it runs in this process: not null), and reads the acquisition's counters for the
// per-camera frame watchdogs and the trigger watchdog.
void watch_chain(health::HealthComponent& health, SimulatedAcquisition& rig, const platform::Strand* estimation_strand);

}  // namespace rsms::tools
