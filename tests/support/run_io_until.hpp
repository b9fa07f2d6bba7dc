#pragma once
// Runs an io_context in 5 ms slices until `done` holds or 10 s have passed: for tests of Asio shells on real
// devices and sockets (links, inputs), whose handlers run on the test's thread. True when it held.
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <functional>

namespace rsms::test {

inline bool run_io_until(boost::asio::io_context& io, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    io.restart();
    io.run_for(std::chrono::milliseconds(5));
  }
  return done();
}

}  // namespace rsms::test
