// SerialLink on real pseudo-terminals (openpty): raw 8N1 at the configured rate, every byte in order, and a
// reconnect when the device disappears and comes back. I/O waits are bounded by a deadline; no logic sleeps.
#include "platform/links/serial_link.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <vector>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/run_io_until.hpp"

namespace {

using namespace std::chrono_literals;
using rsms::platform::LinkState;
using rsms::platform::SerialLink;
using rsms::platform::SerialLinkConfig;

// One pty pair; the test writes the master (the "camera"), the link opens the slave through a symlink.
struct Pty {
  int master = -1;
  int slave = -1;
  std::string slave_path;
  Pty() {
    char name[256] = {};
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    slave_path = name;
    termios t{};
    tcgetattr(slave, &t);
    cfmakeraw(&t);  // as a real adapter would be: no echo or translation before the link opens it
    tcsetattr(slave, TCSANOW, &t);
  }
  ~Pty() { close_all(); }
  void close_all() {
    if (slave >= 0) ::close(slave);
    if (master >= 0) ::close(master);
    slave = master = -1;
  }
  // Writes what the pty takes now without blocking (its buffer is a few kB); returns bytes written.
  std::size_t write_some(const std::vector<std::byte>& bytes, std::size_t from) const {
    const int flags = fcntl(master, F_GETFL);
    fcntl(master, F_SETFL, flags | O_NONBLOCK);
    const ssize_t n = ::write(master, bytes.data() + from, bytes.size() - from);
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
};

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char templ[] = "/tmp/rsms-links-XXXXXX";
    path = mkdtemp(templ);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

using rsms::test::run_io_until;

std::vector<std::byte> pattern(std::size_t n, unsigned seed) {
  std::vector<std::byte> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = std::byte((i * 131 + seed) & 0xFF);  // includes 0x0D, 0x11, 0x13...
  return v;
}

TEST(SerialLink, DeliversEveryByteInOrderInRaw8N1AtTheConfiguredBaudRate) {
  RSMS_VERIFIES("LLR-ACQ-014");
  Pty pty;
  boost::asio::io_context io;
  std::vector<std::byte> got;
  std::vector<LinkState> states;
  SerialLink link(
      io, {pty.slave_path, 57600}, [&](std::span<const std::byte> b) { got.insert(got.end(), b.begin(), b.end()); },
      [&](LinkState s, const std::string&) { states.push_back(s); });
  link.start();
  ASSERT_TRUE(run_io_until(io, [&] { return link.state() == LinkState::kOpen; }));
  termios t{};
  ASSERT_EQ(tcgetattr(pty.slave, &t), 0);
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ISIG), 0u);
  EXPECT_EQ(t.c_iflag & (ICRNL | IXON | ISTRIP), 0u);
  EXPECT_EQ(t.c_oflag & OPOST, 0u);
  EXPECT_EQ(cfgetispeed(&t), static_cast<speed_t>(B57600));

  const auto sent = pattern(20000, 3);
  std::size_t written = 0;
  ASSERT_TRUE(run_io_until(io, [&] {
    written += pty.write_some(sent, written);  // the link drains the pty while the io_context runs
    return got.size() >= sent.size();
  }));
  EXPECT_EQ(got, sent);
  EXPECT_EQ(link.counters().bytes, sent.size());
  EXPECT_GE(link.counters().reads, 5u);  // bounded buffer: 20 kB cannot come in one 4 kB read
  link.stop();
  run_io_until(io, [&] { return link.state() == LinkState::kClosed; });
  EXPECT_EQ(states, (std::vector<LinkState>{LinkState::kOpen, LinkState::kClosed}));
}

TEST(SerialLink, ReconnectsWhenTheDeviceDisappearsAndComesBack) {
  RSMS_VERIFIES("LLR-ACQ-015", "LLR-ACQ-014");
  TempDir dir;
  const auto dev = dir.path / "camera-left";
  auto pty = std::make_unique<Pty>();
  std::filesystem::create_symlink(pty->slave_path, dev);
  boost::asio::io_context io;
  std::vector<std::byte> got;
  std::vector<std::string> events;
  SerialLinkConfig cfg{dev.string(), 115200, 20ms};
  SerialLink link(
      io, cfg, [&](std::span<const std::byte> b) { got.insert(got.end(), b.begin(), b.end()); },
      [&](LinkState s, const std::string& why) { events.push_back(std::string(to_string(s)) + " " + why); });
  link.start();
  ASSERT_TRUE(run_io_until(io, [&] { return link.state() == LinkState::kOpen; }));
  const auto first = pattern(1000, 1);
  std::size_t written = 0;
  ASSERT_TRUE(run_io_until(io, [&] {
    written += pty->write_some(first, written);
    return got.size() >= first.size();
  }));

  // Unplug: the far end closes and the device node goes away.
  pty->close_all();
  std::filesystem::remove(dev);
  ASSERT_TRUE(run_io_until(io, [&] { return link.state() == LinkState::kDown; }));
  ASSERT_TRUE(run_io_until(io, [&] { return link.counters().open_failures >= 3; }));  // retrying on its timer
  EXPECT_EQ(link.counters().losses, 1u);
  EXPECT_LT(link.counters().open_failures, 1000u);  // a timer, not a busy loop

  // Plug back in: a new pty behind the same path.
  auto again = std::make_unique<Pty>();
  std::filesystem::create_symlink(again->slave_path, dev);
  ASSERT_TRUE(run_io_until(io, [&] { return link.state() == LinkState::kOpen; }));
  EXPECT_EQ(link.counters().opens, 2u);
  const auto second = pattern(3000, 2);
  written = 0;
  ASSERT_TRUE(run_io_until(io, [&] {
    written += again->write_some(second, written);
    return got.size() >= first.size() + second.size();
  }));
  std::vector<std::byte> expected = first;
  expected.insert(expected.end(), second.begin(), second.end());
  EXPECT_EQ(got, expected);
  ASSERT_GE(events.size(), 3u);
  EXPECT_NE(events[1].find("DOWN " + dev.string() + ": lost"), std::string::npos) << events[1];
  link.stop();
  run_io_until(io, [&] { return link.state() == LinkState::kClosed; });
}

TEST(SerialLink, AMissingDeviceIsRetriedAndReportedWithItsPath) {
  RSMS_VERIFIES("LLR-ACQ-015");
  boost::asio::io_context io;
  std::string last;
  SerialLink link(io, {"/nonexistent/rsms-tty", 115200, 10ms}, {},
                  [&](LinkState, const std::string& why) { last = why; });
  link.start();
  ASSERT_TRUE(run_io_until(io, [&] { return link.counters().open_failures >= 2; }));
  EXPECT_EQ(link.state(), LinkState::kDown);
  EXPECT_NE(last.find("/nonexistent/rsms-tty"), std::string::npos);
  link.stop();
  run_io_until(io, [&] { return link.state() == LinkState::kClosed; });
}

}  // namespace
