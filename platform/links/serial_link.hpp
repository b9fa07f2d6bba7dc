#pragma once
// SerialLink: one tty (RS-422 adapter, USB serial, pseudo-terminal) read asynchronously on a strand.
//
// Raw mode, the configured baud rate, 8 data bits, no parity, 1 stop bit, no flow control. Reads go into
// one fixed buffer and are handed to the DataHandler on the strand. On a read error or end of file (device
// unplugged; for a pty, the master side closed) the port is closed, the loss reported, and opening the same
// path is retried every reopen_interval on a steady timer until it works.
//
// Lifetime: call stop() and let the io_context run (or stop it) before destroying the link.
#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <string>

#include "platform/links/link_types.hpp"

namespace rsms::platform {

struct SerialLinkConfig {
  std::string device;                                // e.g. /dev/ttyUSB0 or a udev/pty symlink
  unsigned baud_rate = 115200;                       // accepted and ignored by a pty
  std::chrono::milliseconds reopen_interval{200};    // retry period while the device is missing
  static constexpr std::size_t kBufferBytes = 4096;  // one read's worth (about 0.36 s at 115200 baud)
};

class SerialLink {
 public:
  SerialLink(boost::asio::io_context& io, SerialLinkConfig config, DataHandler on_data, StateHandler on_state = {});
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;

  void start();  // opens (or starts retrying) on the strand
  void stop();   // closes on the strand; no callbacks after the io_context has run the posted close

  // Snapshots, to be read on the strand or when the io_context is not running.
  LinkState state() const { return state_; }
  const LinkCounters& counters() const { return counters_; }

 private:
  void try_open();
  void read();
  void lost(const std::string& why);
  void set_state(LinkState s, const std::string& detail);

  SerialLinkConfig config_;
  DataHandler on_data_;
  StateHandler on_state_;
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::serial_port port_;
  boost::asio::steady_timer timer_;
  std::array<std::byte, SerialLinkConfig::kBufferBytes> buffer_{};
  bool running_ = false;
  LinkState state_ = LinkState::kClosed;
  LinkCounters counters_{};
};

}  // namespace rsms::platform
