#include "kriging/session_worker.h"

#include <cassert>
#include <chrono>

namespace bionic::kriging {

SessionWorker::SessionWorker(std::function<void()> done)
    : done_(std::move(done)), thread_([this] { Loop(/*lowered=*/false); }) {}

SessionWorker::~SessionWorker() {
  {
    MutexLock lock(&mutex_);
    changed_.Wait(lock, [&]() REQUIRES(mutex_) { return !started_ || finished_; });
    stop_ = true;
  }
  changed_.SignalAll();
  thread_.join();
  if (lowered_thread_.joinable()) lowered_thread_.join();
}

void SessionWorker::Start(std::function<void()> job) {
  bool lowered = false;
  {
    MutexLock lock(&mutex_);
    assert(!started_);
    job_ = std::move(job);
    started_ = true;
    taken_ = finished_ = false;
    job_lowered_ = lowered = work_.heavy();
  }
  if (lowered && !lowered_thread_.joinable()) {
    lowered_thread_ = std::thread([this] { Loop(/*lowered=*/true); });
  }
  changed_.SignalAll();
}

bool SessionWorker::idle() const {
  MutexLock lock(&mutex_);
  return !started_;
}

bool SessionWorker::finished() const {
  MutexLock lock(&mutex_);
  return started_ && finished_;
}

bool SessionWorker::heavy() const {
  MutexLock lock(&mutex_);
  return work_.heavy();
}

void SessionWorker::Collect() {
  MutexLock lock(&mutex_);
  assert(started_ && finished_);
  started_ = finished_ = false;
}

void SessionWorker::Wait() {
  MutexLock lock(&mutex_);
  changed_.Wait(lock, [&]() REQUIRES(mutex_) { return !started_ || finished_; });
}

void SessionWorker::Loop(bool lowered) {
  if (lowered) LowerThisThreadPriority(kHeavySessionNice);
  for (;;) {
    std::function<void()> job;
    {
      MutexLock lock(&mutex_);
      changed_.Wait(lock, [&]() REQUIRES(mutex_) {
        return stop_ || (started_ && !taken_ && job_lowered_ == lowered);
      });
      if (stop_) return;
      taken_ = true;
      job = std::move(job_);
    }
    const auto began = std::chrono::steady_clock::now();
    job();
    const auto ended = std::chrono::steady_clock::now();
    {
      MutexLock lock(&mutex_);
      finished_ = true;
      // Whether the next update runs on the lowered thread: HeavyWork's rules.
      work_.Record(ended - began, began - last_ended_);
      last_ended_ = ended;
    }
    changed_.SignalAll();
    if (done_) done_();
  }
}

}  // namespace bionic::kriging
