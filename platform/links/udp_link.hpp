#pragma once
// UdpLink: the wireless bench link; one datagram per camera frame, read asynchronously on a strand.
//
// Binds a local address and port; each datagram is delivered whole (with its sender) to the DataHandler.
// Datagrams larger than max_datagram are counted and dropped. If the bind fails (port in use, address
// gone) or the socket errors, the socket is closed and re-bound every reopen_interval on a steady timer.
//
// Lifetime: call stop() and let the io_context run (or stop it) before destroying the link.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <string>
#include <vector>

#include "platform/links/link_types.hpp"

namespace rsms::platform {

struct UdpLinkConfig {
  std::string bind_address = "127.0.0.1";
  unsigned short port = 0;  // 0: an ephemeral port (see UdpLink::local_port())
  std::size_t max_datagram = 2048;
  std::chrono::milliseconds reopen_interval{200};
};

class UdpLink {
 public:
  using DatagramHandler = std::function<void(std::span<const std::byte>, const boost::asio::ip::udp::endpoint& from)>;
  UdpLink(boost::asio::io_context& io, UdpLinkConfig config, DatagramHandler on_datagram, StateHandler on_state = {});
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  void start();
  void stop();
  // Bound port (0 until open). Read on the strand or when the io_context is not running.
  unsigned short local_port() const { return local_port_; }
  LinkState state() const { return state_; }
  const LinkCounters& counters() const { return counters_; }

 private:
  void try_open();
  void receive();
  void retry_later(const std::string& why);
  void set_state(LinkState s, const std::string& detail);

  UdpLinkConfig config_;
  DatagramHandler on_datagram_;
  StateHandler on_state_;
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::ip::udp::socket socket_;
  boost::asio::steady_timer timer_;
  boost::asio::ip::udp::endpoint sender_;
  std::vector<std::byte> buffer_;  // max_datagram + 1: one byte more tells an oversize datagram
  bool running_ = false;
  unsigned short local_port_ = 0;
  LinkState state_ = LinkState::kClosed;
  LinkCounters counters_{};
};

}  // namespace rsms::platform
