#include "kriging/session_worker.h"

#include <cassert>
#include <chrono>

#include "core/thread_priority.h"

namespace bionic::kriging {

SessionWorker::SessionWorker(std::function<void()> done)
    : done_(std::move(done)), thread_([this] { Loop(); }) {}

SessionWorker::~SessionWorker() {
  {
    MutexLock lock(&mutex_);
    changed_.Wait(lock, [&]() REQUIRES(mutex_) { return !started_ || finished_; });
    stop_ = true;
  }
  changed_.SignalAll();
  thread_.join();
}

void SessionWorker::Start(std::function<void()> job) {
  {
    MutexLock lock(&mutex_);
    assert(!started_);
    job_ = std::move(job);
    started_ = true;
    finished_ = false;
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

void SessionWorker::Collect() {
  MutexLock lock(&mutex_);
  assert(started_ && finished_);
  started_ = finished_ = false;
}

void SessionWorker::Wait() {
  MutexLock lock(&mutex_);
  changed_.Wait(lock, [&]() REQUIRES(mutex_) { return !started_ || finished_; });
}

void SessionWorker::Loop() {
  for (;;) {
    std::function<void()> job;
    {
      MutexLock lock(&mutex_);
      changed_.Wait(lock, [&]() REQUIRES(mutex_) { return stop_ || (started_ && !finished_); });
      if (stop_) return;
      job = std::move(job_);
    }
    const auto began = std::chrono::steady_clock::now();
    job();
    // A long update marks a heavy session: its later ones yield to the others' short ones.
    if (std::chrono::steady_clock::now() - began >= kHeavySessionWork) {
      LowerThisThreadPriority(kHeavySessionNice);
    }
    {
      MutexLock lock(&mutex_);
      finished_ = true;
    }
    changed_.SignalAll();
    if (done_) done_();
  }
}

}  // namespace bionic::kriging
