// The trigger-unit link as a TriggerInput (components/acquisition/link_trigger_input.hpp), over a real
// pseudo-terminal and a real UDP socket on loopback: the writer plays the bytes of the TG's firmware model
// (TriggerUnitModel) with corrupted frames and garbage among them; every valid report arrives once, in order, and
// every corrupted one is counted and never delivered. I/O waits are bounded by a deadline; no logic sleeps.
#include "components/acquisition/link_trigger_input.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <filesystem>
#include <functional>
#include <vector>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/run_io_until.hpp"

namespace rsms::acquisition {
namespace {

using namespace std::chrono_literals;
using std::chrono::nanoseconds;

// The reports the TG sends for `revolutions` revolutions at 293 rpm, 7/rev (its firmware model, pulses on time).
std::vector<TriggerReport> fired_reports(int revolutions) {
  TriggerUnitModel tg;
  const nanoseconds period(static_cast<std::int64_t>(60.0e9 / 293.0));
  std::vector<TriggerReport> out;
  for (int r = 0; r <= revolutions; ++r) {
    const nanoseconds pulse = r * period;
    while (auto f = tg.poll(pulse)) out.push_back(f->report);
    tg.on_pulse(pulse);
  }
  return out;
}

std::vector<std::byte> encoded(const TriggerReport& r) {
  std::vector<std::byte> bytes(kTriggerFrameBytes);
  EXPECT_EQ(encode_trigger_report(r, bytes), kTriggerFrameBytes);
  return bytes;
}

// The byte stream of `reports` with every 10th frame corrupted in its counter field (a bit error the CRC catches)
// and 3 bytes of line noise after every 25th; `kept` gets the reports a receiver must deliver.
struct Played {
  std::vector<std::byte> bytes;
  std::vector<TriggerReport> kept;
  std::uint64_t corrupted = 0;
  std::uint64_t garbage = 0;
};
Played play(const std::vector<TriggerReport>& reports) {
  Played p;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    auto frame = encoded(reports[i]);
    if (i % 10 == 9) {
      frame[12] ^= std::byte{0x5A};
      ++p.corrupted;
    } else {
      p.kept.push_back(reports[i]);
    }
    p.bytes.insert(p.bytes.end(), frame.begin(), frame.end());
    if (i % 25 == 24) {
      for (std::byte b : {std::byte{0x00}, std::byte{0xFF}, std::byte{0x14}}) p.bytes.push_back(b);
      p.garbage += 3;
    }
  }
  return p;
}

struct Pty {
  int master = -1;
  int slave = -1;
  std::filesystem::path dir;
  std::filesystem::path device;  // a symlink to the slave, as a udev rule names a real adapter
  Pty() {
    char name[256] = {};
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    termios t{};
    tcgetattr(slave, &t);
    cfmakeraw(&t);
    tcsetattr(slave, TCSANOW, &t);
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
    char templ[] = "/tmp/rsms-trigger-XXXXXX";
    dir = mkdtemp(templ);
    device = dir / "ttyTRIGGER";
    std::filesystem::create_symlink(name, device);
  }
  ~Pty() {
    if (slave >= 0) ::close(slave);
    if (master >= 0) ::close(master);
    std::filesystem::remove_all(dir);
  }
  std::size_t write_some(const std::vector<std::byte>& bytes, std::size_t from) const {
    const ssize_t n = ::write(master, bytes.data() + from, std::min<std::size_t>(bytes.size() - from, 997));
    return n > 0 ? static_cast<std::size_t>(n) : 0;  // odd chunks: frames split across reads
  }
};

using rsms::test::run_io_until;

TEST(LinkTriggerInput, ASerialLinkDeliversEveryValidReportInOrderAndCountsEveryCorruptedOne) {
  RSMS_VERIFIES("LLR-DEP-010", "HLR-DEP-002");
  Pty pty;
  boost::asio::io_context io;
  TriggerLinkConfig config;
  config.serial.device = pty.device.string();
  config.serial.baud_rate = 115200;
  LinkTriggerInput input(io, config);
  EXPECT_EQ(input.describe(), "serial " + pty.device.string() + " 115200 8N1");
  std::vector<TriggerReport> got;
  input.start([&](const TriggerReport& r) { got.push_back(r); });
  ASSERT_TRUE(run_io_until(io, [&] { return input.counters().link_state == platform::LinkState::kOpen; }));

  const std::vector<TriggerReport> fired = fired_reports(100);
  ASSERT_EQ(fired.size(), 99u * 7u);  // the first revolution only measures the period
  const Played played = play(fired);
  std::size_t written = 0;
  ASSERT_TRUE(run_io_until(io, [&] {
    written += pty.write_some(played.bytes, written);
    return input.counters().decoder.bytes_in >= played.bytes.size();
  }));
  const TriggerInputCounters c = input.counters();
  EXPECT_EQ(got, played.kept);  // every valid report once, in firing order; no corrupted one
  EXPECT_EQ(c.delivered, played.kept.size());
  EXPECT_EQ(c.decoder.bad_crc, played.corrupted);
  EXPECT_EQ(c.decoder.frames_rejected(), played.corrupted);
  // A rejected frame costs one byte (its sync word's first); its other 24 are hunted through as garbage (ICD resync).
  EXPECT_EQ(c.decoder.garbage_bytes, played.garbage + (kTriggerFrameBytes - 1) * played.corrupted);
  EXPECT_EQ(c.decoder.bytes_in, kTriggerFrameBytes * c.decoder.reports_accepted + c.decoder.frames_rejected() +
                                    c.decoder.garbage_bytes);  // nothing left buffered
  EXPECT_EQ(c.link_opens, 1u);
  EXPECT_EQ(got.front().flags & kTriggerFlagRestart, kTriggerFlagRestart);  // the TG's first report since power-up

  // After stop() no report reaches the sink, though the bytes still arrive until the close has run.
  input.stop();
  const std::size_t before = got.size();
  const auto more = encoded(fired.back());
  pty.write_some(more, 0);
  run_io_until(io, [&] { return input.counters().link_state == platform::LinkState::kClosed; });
  EXPECT_EQ(got.size(), before);
  EXPECT_EQ(input.counters().delivered, before);
}

TEST(LinkTriggerInput, ALostDeviceFlushesAHalfFrameSoItNeverJoinsTheNextOpensBytes) {
  RSMS_VERIFIES("LLR-DEP-012");
  auto pty = std::make_unique<Pty>();
  const std::filesystem::path device = pty->device;
  boost::asio::io_context io;
  TriggerLinkConfig config;
  config.serial.device = device.string();
  config.serial.reopen_interval = 20ms;
  LinkTriggerInput input(io, config);
  std::vector<TriggerReport> got;
  input.start([&](const TriggerReport& r) { got.push_back(r); });
  ASSERT_TRUE(run_io_until(io, [&] { return input.counters().link_state == platform::LinkState::kOpen; }));
  const std::vector<TriggerReport> fired = fired_reports(2);
  auto half = encoded(fired[0]);
  half.resize(12);  // the TG unplugged in the middle of a report
  pty->write_some(half, 0);
  ASSERT_TRUE(run_io_until(io, [&] { return input.counters().decoder.bytes_in == 12; }));
  ::close(pty->master);  // the device is gone: end of file / EIO on the slave
  pty->master = -1;
  ASSERT_TRUE(run_io_until(io, [&] { return input.counters().link_losses == 1; }));
  EXPECT_EQ(input.counters().decoder.truncated, 1u);  // counted, not kept for the next open
  EXPECT_EQ(input.counters().decoder.reports_accepted, 0u);
  EXPECT_TRUE(got.empty());
  input.stop();
  run_io_until(io, [&] { return input.counters().link_state == platform::LinkState::kClosed; });
}

TEST(LinkTriggerInput, AUdpLinkTakesOneReportPerDatagramFromItsPeerOnly) {
  RSMS_VERIFIES("LLR-DEP-011", "HLR-DEP-002");
  boost::asio::io_context io;
  TriggerLinkConfig config;
  config.kind = TriggerLinkKind::kUdp;
  config.udp.bind_address = "127.0.0.1";
  config.udp.port = 0;  // an ephemeral port: tests run in parallel
  config.udp_peer = "127.0.0.1";
  LinkTriggerInput input(io, config);
  EXPECT_EQ(input.describe(), "udp 127.0.0.1:0 from 127.0.0.1");
  std::vector<TriggerReport> got;
  input.start([&](const TriggerReport& r) { got.push_back(r); });
  ASSERT_TRUE(run_io_until(io, [&] { return input.local_port() != 0; }));
  const boost::asio::ip::udp::endpoint to(boost::asio::ip::make_address("127.0.0.1"), input.local_port());

  boost::asio::ip::udp::socket tg(io, boost::asio::ip::udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  boost::asio::ip::udp::socket stranger(io,
                                        boost::asio::ip::udp::endpoint(boost::asio::ip::make_address("127.0.0.2"), 0));
  const std::vector<TriggerReport> fired = fired_reports(10);
  std::vector<TriggerReport> kept;
  std::uint64_t datagrams = 0;
  for (std::size_t i = 0; i < fired.size(); ++i) {
    auto frame = encoded(fired[i]);
    if (i == 5) frame[20] ^= std::byte{0x01};  // a bit error: bad CRC
    if (i == 9) frame.resize(17);              // a short datagram: truncated
    if (i != 5 && i != 9) kept.push_back(fired[i]);
    tg.send_to(boost::asio::buffer(frame), to);
    ++datagrams;
  }
  stranger.send_to(boost::asio::buffer(encoded(fired[0])), to);  // a valid report, but not from the TG
  ASSERT_TRUE(run_io_until(io, [&] {
    const auto c = input.counters();
    return c.delivered + c.decoder.frames_rejected() >= datagrams && c.foreign_datagrams == 1;
  }));
  const TriggerInputCounters c = input.counters();
  EXPECT_EQ(got, kept);
  EXPECT_EQ(c.decoder.bad_crc, 1u);
  EXPECT_EQ(c.decoder.truncated, 1u);
  EXPECT_EQ(c.foreign_datagrams, 1u);
  input.stop();
  run_io_until(io, [&] { return input.counters().link_state == platform::LinkState::kClosed; });
  EXPECT_THROW(LinkTriggerInput(io, TriggerLinkConfig{TriggerLinkKind::kUdp, {}, {}, "tg.local"}),
               std::invalid_argument);
}

}  // namespace
}  // namespace rsms::acquisition
