// UdpLink on real sockets, 127.0.0.1 only: whole datagrams with their sender, oversize counted, and a
// re-bind when the port is taken and then freed. I/O waits bounded by a deadline.
#include "platform/links/udp_link.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/run_io_until.hpp"

namespace {

using namespace std::chrono_literals;
using boost::asio::ip::udp;
using rsms::platform::LinkState;
using rsms::platform::UdpLink;

using rsms::test::run_io_until;

void send(udp::socket& s, unsigned short port, std::size_t size, unsigned char fill) {
  std::vector<unsigned char> d(size, fill);
  s.send_to(boost::asio::buffer(d), udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
}

TEST(UdpLink, DeliversWholeDatagramsWithTheirSenderAndCountsOversizeOnes) {
  RSMS_VERIFIES("LLR-ACQ-016");
  boost::asio::io_context io;
  std::vector<std::vector<std::byte>> got;
  udp::endpoint from;
  UdpLink link(io, {"127.0.0.1", 0, 256, 20ms}, [&](std::span<const std::byte> d, const udp::endpoint& e) {
    got.emplace_back(d.begin(), d.end());
    from = e;
  });
  link.start();
  ASSERT_TRUE(run_io_until(io, [&] { return link.state() == LinkState::kOpen; }));
  ASSERT_NE(link.local_port(), 0);
  udp::socket tx(io, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  send(tx, link.local_port(), 61, 0xA1);
  send(tx, link.local_port(), 300, 0xB2);  // larger than 256: dropped, counted
  send(tx, link.local_port(), 256, 0xC3);
  ASSERT_TRUE(run_io_until(io, [&] { return got.size() == 2 && link.counters().oversize == 1; }));
  EXPECT_EQ(got[0].size(), 61u);
  EXPECT_EQ(got[0][0], std::byte{0xA1});
  EXPECT_EQ(got[1].size(), 256u);
  EXPECT_EQ(got[1][255], std::byte{0xC3});
  EXPECT_EQ(from.port(), tx.local_endpoint().port());
  EXPECT_EQ(link.counters().bytes, 61u + 256u);
  link.stop();
  run_io_until(io, [&] { return link.state() == LinkState::kClosed; });
}

TEST(UdpLink, RebindsWhenItsPortIsTakenAndThenFreed) {
  RSMS_VERIFIES("LLR-ACQ-015", "LLR-ACQ-016");
  boost::asio::io_context io;
  auto squatter = std::make_unique<udp::socket>(io, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  const unsigned short port = squatter->local_endpoint().port();
  std::size_t got = 0;
  UdpLink link(io, {"127.0.0.1", port, 2048, 10ms}, [&](std::span<const std::byte>, const udp::endpoint&) { ++got; });
  link.start();
  ASSERT_TRUE(run_io_until(io, [&] { return link.counters().open_failures >= 2; }));
  EXPECT_EQ(link.state(), LinkState::kDown);
  squatter.reset();  // the port comes free
  ASSERT_TRUE(run_io_until(io, [&] { return link.state() == LinkState::kOpen; }));
  EXPECT_EQ(link.local_port(), port);
  udp::socket tx(io, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  send(tx, port, 61, 0x5A);
  ASSERT_TRUE(run_io_until(io, [&] { return got == 1; }));
  link.stop();
  run_io_until(io, [&] { return link.state() == LinkState::kClosed; });
}

}  // namespace
