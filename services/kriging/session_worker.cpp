#include "kriging/session_worker.h"

#include <cassert>
#include <chrono>

#include "core/thread_priority.h"

namespace bionic::kriging {

SessionWorker::SessionWorker(std::function<void()> done)
    : done_(std::move(done)), thread_([this] { Loop(); }) {}

SessionWorker::~SessionWorker() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !started_ || finished_; });
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void SessionWorker::Start(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    assert(!started_);
    job_ = std::move(job);
    started_ = true;
    finished_ = false;
  }
  changed_.notify_all();
}

bool SessionWorker::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !started_;
}

bool SessionWorker::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return started_ && finished_;
}

void SessionWorker::Collect() {
  std::lock_guard<std::mutex> lock(mutex_);
  assert(started_ && finished_);
  started_ = finished_ = false;
}

void SessionWorker::Wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return !started_ || finished_; });
}

void SessionWorker::Loop() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || (started_ && !finished_); });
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
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    changed_.notify_all();
    if (done_) done_();
  }
}

}  // namespace bionic::kriging
