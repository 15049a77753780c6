// One condition variable that several readers' data callbacks signal, so a service's loop
// sleeps until something arrives (or a timeout passes) instead of polling.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace bionic::dds {

class Wakeup {
 public:
  void Notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    changed_.notify_one();
  }
  // True when notified since the last wait; false at the timeout.
  bool Wait(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool woke = changed_.wait_for(lock, timeout, [&] { return pending_; });
    pending_ = false;
    return woke;
  }
  // Binds to Reader<T>::SetDataCallback.
  auto Callback() {
    return [this] { Notify(); };
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool pending_ = false;
};

}  // namespace bionic::dds
