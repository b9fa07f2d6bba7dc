#pragma once
// LinkTriggerInput: the trigger-unit link as a TriggerInput (issue 17 item 2; docs/trigger-link-icd.md). The trigger
// generator sends one 25-byte report per trigger it fires over a serial line (RS-422 through a tty) or, on the
// wireless bench, one report per UDP datagram; this reads them through platform/links (the same SerialLink and
// UdpLink the camera links use), decodes them with a TriggerReportDecoder and hands each valid report to the sink in
// the order the TG sent them. A corrupted report is counted by the decoder (bad CRC, bad length, truncated, garbage)
// and never delivered; the decoder resynchronises on the next sync word.
//
//   serial: bytes in any chunking -> decoder; a link loss (device unplugged) flushes a partial frame (counted as
//           truncated), so that bytes of a lost device never join those of the next open;
//   udp:    one datagram -> decoder -> flush (a short datagram is a truncated report); a datagram from another
//           sender than the configured peer is counted and dropped.
//
// Threading: the links call back on their own strand; the sink is called there, under the input's lock, one report
// at a time. The sink must not call stop() or counters() (it would wait for itself). stop() takes the lock, so that
// once it has returned the sink is not called again (TriggerInput's contract).
// Lifetime: call stop() and let the io_context run (or stop it) before destroying the input (as for the links).
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "components/acquisition/trigger_input.hpp"
#include "components/acquisition/trigger_report_codec.hpp"
#include "platform/links/serial_link.hpp"
#include "platform/links/udp_link.hpp"

namespace rsms::acquisition {

enum class TriggerLinkKind { kSerial, kUdp };

struct TriggerLinkConfig {
  TriggerLinkKind kind = TriggerLinkKind::kSerial;
  platform::SerialLinkConfig serial;  // kSerial: the tty and its baud rate
  platform::UdpLinkConfig udp;        // kUdp: the local address and port
  std::string udp_peer;               // kUdp: the TG's IPv4 address; empty: any sender
};

struct TriggerInputCounters {
  TriggerDecoderCounters decoder;       // bytes in, accepted, bad CRC / length / type / index, truncated, garbage
  std::uint64_t delivered = 0;          // reports handed to the sink (== decoder.reports_accepted while running)
  std::uint64_t after_stop = 0;         // reports decoded after stop(), not delivered
  std::uint64_t foreign_datagrams = 0;  // udp: datagrams from another sender than udp_peer, dropped unread
  std::uint64_t link_opens = 0;         // the first open and every reconnect
  std::uint64_t link_losses = 0;        // the device or socket lost after being open
  platform::LinkState link_state = platform::LinkState::kClosed;
};

class LinkTriggerInput final : public TriggerInput {
 public:
  // Throws std::invalid_argument for a udp_peer that is not an IPv4 address.
  LinkTriggerInput(boost::asio::io_context& io, TriggerLinkConfig config);
  ~LinkTriggerInput() override;

  void start(Sink sink) override;
  void stop() override;
  // "serial /dev/ttyS3 115200 8N1" or "udp 127.0.0.1:5000 from 10.61.0.30" ("from any sender").
  std::string describe() const override;

  // A consistent snapshot, from any thread but the sink's.
  TriggerInputCounters counters() const;
  // udp: the bound port (0 until open); any thread but the sink's.
  unsigned short local_port() const;

 private:
  void on_bytes(std::span<const std::byte> bytes, bool whole_datagram);
  void on_state(platform::LinkState state);

  TriggerLinkConfig config_;
  mutable std::mutex mutex_;  // guards everything below; held while the sink runs
  Sink sink_;
  bool running_ = false;
  TriggerReportDecoder decoder_;
  TriggerInputCounters counters_{};
  std::unique_ptr<platform::SerialLink> serial_;
  std::unique_ptr<platform::UdpLink> udp_;
};

}  // namespace rsms::acquisition
