// One session's kriging on a thread of its own, so that a session whose update takes long (a
// big grid, a flood of readings) does not hold up the maps of the others: each is served in
// its own time. While the session is heavy (HeavyWork, core/thread_priority.h: an update of
// kHeavySessionWork or more, or many back to back) its updates run on a second thread of the
// lowest priority, so that the others' short updates come first; once it is light again they
// return to the first thread (a thread once lowered cannot be raised again). The service's
// loop hands the worker a job and later collects it; in between the job alone touches the
// session's kriging state.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "core/mutex.h"
#include "core/thread_priority.h"

namespace bionic::kriging {

class SessionWorker {
 public:
  // `done` runs on the worker's thread each time a job finishes (to wake the loop).
  explicit SessionWorker(std::function<void()> done);
  // Waits for the job in progress, then ends the threads.
  ~SessionWorker();
  SessionWorker(const SessionWorker&) = delete;
  SessionWorker& operator=(const SessionWorker&) = delete;

  // Runs `job` on the worker's thread (the lowered one while the session is heavy); requires
  // idle().
  void Start(std::function<void()> job);
  // No job, or the last one collected.
  bool idle() const;
  // The job is done and not yet collected.
  bool finished() const;
  // Requires finished(): the worker is idle again.
  void Collect();
  // Until the job in progress, if any, is done (finished() then holds if one was started).
  void Wait();
  // Whether the next job runs on the lowered thread.
  bool heavy() const;

 private:
  void Loop(bool lowered);

  std::function<void()> done_;
  mutable Mutex mutex_;
  CondVar changed_;
  std::function<void()> job_ GUARDED_BY(mutex_);
  bool started_ GUARDED_BY(mutex_) = false;      // a job was handed over and not collected
  bool taken_ GUARDED_BY(mutex_) = false;        // ... a thread runs it
  bool finished_ GUARDED_BY(mutex_) = false;     // ... and it has run
  bool job_lowered_ GUARDED_BY(mutex_) = false;  // the job is for the lowered thread
  HeavyWork work_ GUARDED_BY(mutex_);
  std::chrono::steady_clock::time_point last_ended_ GUARDED_BY(mutex_);  // of the last job
  bool stop_ GUARDED_BY(mutex_) = false;
  // Last: they start once the members above exist. The lowered one starts with the first job
  // of a heavy session (only the service's loop thread, in Start, touches it before the end).
  std::thread thread_;
  std::thread lowered_thread_;
};

}  // namespace bionic::kriging
