#pragma once
// Waiting on a condition in tests over real processes and DDS, whose discovery and delivery
// times vary with the machine's load: poll, never sleep a fixed time.

#include <chrono>
#include <thread>

namespace kvp::test {

/// Polls `pred` every 20 ms until it holds or `timeout` passes; its last value.
template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

}  // namespace kvp::test
