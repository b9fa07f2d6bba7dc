#include "tools/run/health_thread.hpp"

#include "health/acquisition_reader.hpp"

namespace rsms::tools {

HealthThread::HealthThread()
    : runtime_(1), work_(boost::asio::make_work_guard(runtime_.context())), thread_([this] { runtime_.run(); }) {}

HealthThread::~HealthThread() { stop(); }

void HealthThread::stop() {
  if (!thread_.joinable()) return;
  work_.reset();
  runtime_.stop();
  thread_.join();
}

void watch_chain(health::HealthComponent& health, SimulatedAcquisition& rig,
                 const platform::Strand* estimation_strand) {
  health.watch_strand("acquisition", rig.acquisition().strand());
  if (estimation_strand != nullptr) health.watch_strand("estimation", *estimation_strand);
  health.watch_acquisition(health::acquisition_reader(rig.acquisition()));
}

}  // namespace rsms::tools
