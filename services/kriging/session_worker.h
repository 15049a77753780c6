// One session's kriging on a thread of its own, so that a session whose update takes long (a
// big grid, a flood of readings) does not hold up the maps of the others: each is served in
// its own time. Once an update takes kHeavySessionWork or more, the thread's priority is
// lowered (core/thread_priority.h), so that the others' short updates come first. The service's
// loop hands the worker a job and later collects it; in between the job alone touches the session's
// kriging state.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include "core/mutex.h"

namespace bionic::kriging {

class SessionWorker {
 public:
  // `done` runs on the worker's thread each time a job finishes (to wake the loop).
  explicit SessionWorker(std::function<void()> done);
  // Waits for the job in progress, then ends the thread.
  ~SessionWorker();
  SessionWorker(const SessionWorker&) = delete;
  SessionWorker& operator=(const SessionWorker&) = delete;

  // Runs `job` on the worker's thread; requires idle().
  void Start(std::function<void()> job);
  // No job, or the last one collected.
  bool idle() const;
  // The job is done and not yet collected.
  bool finished() const;
  // Requires finished(): the worker is idle again.
  void Collect();
  // Until the job in progress, if any, is done (finished() then holds if one was started).
  void Wait();

 private:
  void Loop();

  std::function<void()> done_;
  mutable Mutex mutex_;
  CondVar changed_;
  std::function<void()> job_ GUARDED_BY(mutex_);
  bool started_ GUARDED_BY(mutex_) = false;   // a job was handed over and not collected
  bool finished_ GUARDED_BY(mutex_) = false;  // ... and it has run
  bool stop_ GUARDED_BY(mutex_) = false;
  std::thread thread_;  // last: it starts once the members above exist
};

}  // namespace bionic::kriging
