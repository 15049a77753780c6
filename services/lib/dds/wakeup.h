// One condition variable that several readers' data callbacks signal, so a service's loop
// sleeps until something arrives (or a timeout passes) instead of polling.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include "core/mutex.h"

namespace bionic::dds {

class Wakeup {
 public:
  void Notify() {
    {
      MutexLock lock(&mutex_);
      pending_ = true;
    }
    changed_.Signal();
  }
  // True when notified since the last wait; false at the timeout.
  bool Wait(std::chrono::milliseconds timeout) {
    MutexLock lock(&mutex_);
    const bool woke = changed_.WaitFor(lock, timeout, [&]() REQUIRES(mutex_) { return pending_; });
    pending_ = false;
    return woke;
  }
  // Binds to Reader<T>::SetDataCallback.
  auto Callback() {
    return [this] { Notify(); };
  }

 private:
  Mutex mutex_;
  CondVar changed_;
  bool pending_ GUARDED_BY(mutex_) = false;
};

}  // namespace bionic::dds
