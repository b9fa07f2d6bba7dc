#pragma once
// RotorPulseSource: the 1/rev sensor of the virtual rotor (ground side). Fires a steady_timer at each time the
// rotor's azimuth crosses a whole turn (RotorSpeedProfile, exact) and hands the pulse's exact time to a
// callback, as a hardware input latch would. Times: host steady clock in ns; the profile's t = 0 is `t0`.
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <cstdint>
#include <functional>

#include "simulation/rotor_model.hpp"

namespace rsms::simulation {

class RotorPulseSource {
 public:
  using PulseHandler = std::function<void(std::chrono::nanoseconds pulse_time)>;
  RotorPulseSource(boost::asio::io_context& io, RotorSpeedProfile profile, std::chrono::nanoseconds t0,
                   PulseHandler on_pulse);
  void start();  // from the first pulse after now
  void stop();   // no pulse after the io_context has run this
  // While `lose`, pulses are not delivered (a lost 1/rev; the timer keeps running).
  void lose_pulses(bool lose);
  std::uint64_t pulses_fired() const { return fired_; }

 private:
  void arm();
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::steady_timer timer_;
  RotorSpeedProfile profile_;
  std::chrono::nanoseconds t0_;
  PulseHandler on_pulse_;
  std::uint64_t next_n_ = 1;
  std::uint64_t fired_ = 0;
  bool running_ = false;
  bool lose_ = false;
};

}  // namespace rsms::simulation
