#include "simulation/rotor_pulse_source.hpp"

#include <boost/asio/bind_executor.hpp>
#include <boost/asio/post.hpp>
#include <cmath>
#include <numbers>
#include <utility>

namespace rsms::simulation {

namespace asio = boost::asio;

RotorPulseSource::RotorPulseSource(asio::io_context& io, RotorSpeedProfile profile, std::chrono::nanoseconds t0,
                                   PulseHandler on_pulse)
    : strand_(asio::make_strand(io)),
      timer_(strand_),
      profile_(std::move(profile)),
      t0_(t0),
      on_pulse_(std::move(on_pulse)) {}

void RotorPulseSource::start() {
  asio::post(strand_, [this] {
    if (running_) return;
    running_ = true;
    const auto now = std::chrono::steady_clock::now().time_since_epoch();
    const double turns = profile_.azimuth_rad(std::chrono::duration_cast<std::chrono::nanoseconds>(now) - t0_) /
                         (2.0 * std::numbers::pi);
    next_n_ = turns < 0.0 ? 1 : static_cast<std::uint64_t>(std::floor(turns)) + 1;
    arm();
  });
}

void RotorPulseSource::stop() {
  asio::post(strand_, [this] {
    running_ = false;
    timer_.cancel();
  });
}

void RotorPulseSource::lose_pulses(bool lose) {
  asio::post(strand_, [this, lose] { lose_ = lose; });
}

void RotorPulseSource::arm() {
  const std::chrono::nanoseconds at =
      t0_ + profile_.time_at_azimuth(2.0 * std::numbers::pi * static_cast<double>(next_n_));
  timer_.expires_at(
      std::chrono::steady_clock::time_point(std::chrono::duration_cast<std::chrono::steady_clock::duration>(at)));
  timer_.async_wait(asio::bind_executor(strand_, [this, at](const boost::system::error_code& ec) {
    if (ec || !running_) return;
    ++next_n_;
    if (!lose_) {
      ++fired_;
      on_pulse_(at);  // the latched (exact) time, not the wake-up time
    }
    arm();
  }));
}

}  // namespace rsms::simulation
