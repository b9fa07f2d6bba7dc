#include "platform/links/serial_link.hpp"

#include <boost/asio/post.hpp>

namespace rsms::platform {

namespace asio = boost::asio;

const char* to_string(LinkState state) {
  switch (state) {
    case LinkState::kClosed:
      return "CLOSED";
    case LinkState::kOpen:
      return "OPEN";
    case LinkState::kDown:
      return "DOWN";
  }
  return "?";
}

SerialLink::SerialLink(asio::io_context& io, SerialLinkConfig config, DataHandler on_data, StateHandler on_state)
    : config_(std::move(config)),
      on_data_(std::move(on_data)),
      on_state_(std::move(on_state)),
      strand_(asio::make_strand(io)),
      port_(strand_),
      timer_(strand_) {}

void SerialLink::set_state(LinkState s, const std::string& detail) {
  if (s == state_) return;
  state_ = s;
  if (on_state_) on_state_(s, detail);
}

void SerialLink::start() {
  asio::post(strand_, [this] {
    if (running_) return;
    running_ = true;
    try_open();
  });
}

void SerialLink::stop() {
  asio::post(strand_, [this] {
    running_ = false;
    boost::system::error_code ignored;
    timer_.cancel();
    port_.cancel(ignored);
    port_.close(ignored);
    set_state(LinkState::kClosed, config_.device + ": stopped");
  });
}

void SerialLink::try_open() {
  if (!running_) return;
  boost::system::error_code ec;
  port_.open(config_.device, ec);  // Asio puts the tty in raw mode on open
  using sp = asio::serial_port_base;
  if (!ec) port_.set_option(sp::baud_rate(config_.baud_rate), ec);
  if (!ec) port_.set_option(sp::character_size(8), ec);
  if (!ec) port_.set_option(sp::parity(sp::parity::none), ec);
  if (!ec) port_.set_option(sp::stop_bits(sp::stop_bits::one), ec);
  if (!ec) port_.set_option(sp::flow_control(sp::flow_control::none), ec);
  if (ec) {
    ++counters_.open_failures;
    boost::system::error_code ignored;
    port_.close(ignored);
    set_state(LinkState::kDown, config_.device + ": " + ec.message());
    timer_.expires_after(config_.reopen_interval);
    timer_.async_wait([this](const boost::system::error_code& wait_ec) {
      if (!wait_ec) try_open();
    });
    return;
  }
  ++counters_.opens;
  set_state(LinkState::kOpen, config_.device + ": open at " + std::to_string(config_.baud_rate) + " baud 8N1");
  read();
}

void SerialLink::read() {
  port_.async_read_some(asio::buffer(buffer_), [this](const boost::system::error_code& ec, std::size_t n) {
    if (!running_) return;
    if (ec) {
      lost(ec.message());
      return;
    }
    ++counters_.reads;
    counters_.bytes += n;
    if (n > 0 && on_data_) on_data_({buffer_.data(), n});
    read();
  });
}

void SerialLink::lost(const std::string& why) {
  ++counters_.losses;
  boost::system::error_code ignored;
  port_.close(ignored);
  set_state(LinkState::kDown, config_.device + ": lost (" + why + ")");
  timer_.expires_after(config_.reopen_interval);
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) try_open();
  });
}

}  // namespace rsms::platform
