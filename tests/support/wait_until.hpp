#pragma once
// Polls `done` every 5 ms until it holds or `limit` has passed: for tests that wait on real processes, buses and
// networks (never for the deterministic core, which takes its time as an argument). True when it held.
#include <chrono>
#include <functional>
#include <thread>

namespace rsms::test {

inline bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

}  // namespace rsms::test
