// One condition variable that several readers' data callbacks signal, so a loop sleeps until
// something arrives (or a timeout passes) instead of polling. ServicePump (service_pump.h) uses
// one for a service's loop; a tool or test that reads on its own thread uses it directly:
//
//   Wakeup wakeup;
//   reader->SetDataCallback(wakeup.Callback());
//   while (!done) {
//     for (auto& sample : reader->Take()) Use(sample);
//     wakeup.Wait(std::chrono::milliseconds(200));   // data, or 200 ms, whichever comes first
//   }
//
// A notification is never lost: one that comes while the loop is busy makes the next Wait return
// at once. Several notifications before a Wait count as one, so a loop takes everything that is
// waiting each time it wakes. Meant for one waiting thread; any thread may notify.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include "core/mutex.h"

namespace bionic::dds {

class Wakeup {
 public:
  // Wakes the waiter, or the next Wait if nobody waits now. Thread-safe; cheap enough for a DDS
  // callback.
  void Notify() {
    {
      MutexLock lock(&mutex_);
      pending_ = true;
    }
    changed_.Signal();
  }
  // Returns at once when notified since the last Wait returned, else sleeps until a Notify or the
  // timeout. True when notified (the notification is then used up), false at the timeout.
  bool Wait(std::chrono::milliseconds timeout) {
    MutexLock lock(&mutex_);
    const bool woke = changed_.WaitFor(lock, timeout, [&]() REQUIRES(mutex_) { return pending_; });
    pending_ = false;
    return woke;
  }
  // A callback that calls Notify, for Reader<T>::SetDataCallback. The Wakeup must outlive the
  // reader it is given to.
  auto Callback() {
    return [this] { Notify(); };
  }

 private:
  Mutex mutex_;
  CondVar changed_;
  bool pending_ GUARDED_BY(mutex_) = false;
};

}  // namespace bionic::dds
