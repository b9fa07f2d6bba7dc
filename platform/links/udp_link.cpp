#include "platform/links/udp_link.hpp"

#include <boost/asio/post.hpp>

namespace rsms::platform {

namespace asio = boost::asio;
using asio::ip::udp;

UdpLink::UdpLink(asio::io_context& io, UdpLinkConfig config, DatagramHandler on_datagram, StateHandler on_state)
    : config_(std::move(config)),
      on_datagram_(std::move(on_datagram)),
      on_state_(std::move(on_state)),
      strand_(asio::make_strand(io)),
      socket_(strand_),
      timer_(strand_),
      buffer_(config_.max_datagram + 1) {}

void UdpLink::set_state(LinkState s, const std::string& detail) {
  if (s == state_) return;
  state_ = s;
  if (on_state_) on_state_(s, detail);
}

void UdpLink::start() {
  asio::post(strand_, [this] {
    if (running_) return;
    running_ = true;
    try_open();
  });
}

void UdpLink::stop() {
  asio::post(strand_, [this] {
    running_ = false;
    boost::system::error_code ignored;
    timer_.cancel();
    socket_.close(ignored);
    local_port_ = 0;
    set_state(LinkState::kClosed, "udp: stopped");
  });
}

void UdpLink::retry_later(const std::string& why) {
  boost::system::error_code ignored;
  socket_.close(ignored);
  local_port_ = 0;
  set_state(LinkState::kDown, why);
  timer_.expires_after(config_.reopen_interval);
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) try_open();
  });
}

void UdpLink::try_open() {
  if (!running_) return;
  const std::string where = "udp " + config_.bind_address + ":" + std::to_string(config_.port);
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(config_.bind_address, ec);
  const udp::endpoint local(address, config_.port);
  if (!ec) socket_.open(local.protocol(), ec);
  if (!ec) socket_.bind(local, ec);
  if (ec) {
    ++counters_.open_failures;
    retry_later(where + ": " + ec.message());
    return;
  }
  local_port_ = socket_.local_endpoint(ec).port();
  ++counters_.opens;
  set_state(LinkState::kOpen, where + ": bound");
  receive();
}

void UdpLink::receive() {
  socket_.async_receive_from(asio::buffer(buffer_), sender_,
                             [this](const boost::system::error_code& ec, std::size_t n) {
                               if (!running_) return;
                               if (ec) {
                                 ++counters_.losses;
                                 retry_later("udp: receive failed (" + ec.message() + ")");
                                 return;
                               }
                               if (n > config_.max_datagram) {
                                 ++counters_.oversize;
                               } else {
                                 ++counters_.reads;
                                 counters_.bytes += n;
                                 if (on_datagram_) on_datagram_({buffer_.data(), n}, sender_);
                               }
                               receive();
                             });
}

}  // namespace rsms::platform
