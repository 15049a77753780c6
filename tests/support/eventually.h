// Waiting on a condition with a deadline, never a fixed sleep: true as soon as `probe` holds,
// false once `deadline` has passed without it (it is asked every 100 ms).
#pragma once

#include <chrono>
#include <thread>

namespace bionic::testing {

template <typename Probe>
bool Eventually(Probe probe, std::chrono::seconds deadline = std::chrono::seconds(60)) {
  const auto until = std::chrono::steady_clock::now() + deadline;
  while (std::chrono::steady_clock::now() < until) {
    if (probe()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

}  // namespace bionic::testing
