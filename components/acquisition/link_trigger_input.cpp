#include "components/acquisition/link_trigger_input.hpp"

#include <boost/asio/ip/address_v4.hpp>
#include <optional>
#include <stdexcept>

namespace rsms::acquisition {

namespace asio = boost::asio;

LinkTriggerInput::LinkTriggerInput(asio::io_context& io, TriggerLinkConfig config)
    : config_(std::move(config)), decoder_([this](const TriggerReport& report) {
        // Called from on_bytes() under the lock.
        if (!running_ || !sink_) {
          ++counters_.after_stop;
          return;
        }
        ++counters_.delivered;
        sink_(report);
      }) {
  const auto state = [this](platform::LinkState s, const std::string&) { on_state(s); };
  if (config_.kind == TriggerLinkKind::kSerial) {
    serial_ = std::make_unique<platform::SerialLink>(
        io, config_.serial, [this](std::span<const std::byte> b) { on_bytes(b, false); }, state);
    return;
  }
  std::optional<asio::ip::address_v4> peer;
  if (!config_.udp_peer.empty()) {
    boost::system::error_code ec;
    peer = asio::ip::make_address_v4(config_.udp_peer, ec);
    if (ec) throw std::invalid_argument("trigger link udp_peer '" + config_.udp_peer + "' is not an IPv4 address");
  }
  udp_ = std::make_unique<platform::UdpLink>(
      io, config_.udp,
      [this, peer](std::span<const std::byte> b, const asio::ip::udp::endpoint& from) {
        if (peer && from.address() != asio::ip::address(*peer)) {
          // A datagram from another host on the bench network is not the TG's: not even its bytes are counted in.
          const std::lock_guard lock(mutex_);
          ++counters_.foreign_datagrams;
          return;
        }
        on_bytes(b, true);
      },
      state);
}

LinkTriggerInput::~LinkTriggerInput() = default;

void LinkTriggerInput::start(Sink sink) {
  {
    const std::lock_guard lock(mutex_);
    sink_ = std::move(sink);
    running_ = true;
  }
  if (serial_) serial_->start();
  if (udp_) udp_->start();
}

void LinkTriggerInput::stop() {
  {
    const std::lock_guard lock(mutex_);
    running_ = false;
    decoder_.flush();  // a report cut by the stop is counted as truncated, never half-delivered
  }
  if (serial_) serial_->stop();
  if (udp_) udp_->stop();
}

std::string LinkTriggerInput::describe() const {
  if (config_.kind == TriggerLinkKind::kSerial)
    return "serial " + config_.serial.device + " " + std::to_string(config_.serial.baud_rate) + " 8N1";
  return "udp " + config_.udp.bind_address + ":" + std::to_string(config_.udp.port) + " from " +
         (config_.udp_peer.empty() ? std::string("any sender") : config_.udp_peer);
}

TriggerInputCounters LinkTriggerInput::counters() const {
  const std::lock_guard lock(mutex_);
  TriggerInputCounters c = counters_;
  c.decoder = decoder_.counters();
  return c;
}

unsigned short LinkTriggerInput::local_port() const {
  const std::lock_guard lock(mutex_);
  return udp_ ? udp_->local_port() : 0;
}

void LinkTriggerInput::on_bytes(std::span<const std::byte> bytes, bool whole_datagram) {
  const std::lock_guard lock(mutex_);
  decoder_.feed(bytes);
  if (whole_datagram) decoder_.flush();  // one report per datagram
}

void LinkTriggerInput::on_state(platform::LinkState state) {
  const std::lock_guard lock(mutex_);
  if (state == platform::LinkState::kOpen) ++counters_.link_opens;
  if (state != platform::LinkState::kOpen && counters_.link_state == platform::LinkState::kOpen) {
    if (state == platform::LinkState::kDown) ++counters_.link_losses;
    decoder_.flush();  // bytes of a lost device never join the next open's
  }
  counters_.link_state = state;
}

}  // namespace rsms::acquisition
