// A mutex, its scoped lock and a condition variable that Clang's thread-safety analysis
// understands (core/thread_annotations.h). libstdc++'s std::mutex carries no annotations, so
// these wrap it, as LevelDB's port::Mutex does; they cost nothing beyond std::mutex.
//
//   Mutex mutex_;
//   std::deque<Job> jobs_ GUARDED_BY(mutex_);
//   CondVar ready_;
//
//   void Push(Job job) EXCLUDES(mutex_) {
//     MutexLock lock(&mutex_);
//     jobs_.push_back(std::move(job));
//     ready_.SignalAll();
//   }
//   Job Pop() EXCLUDES(mutex_) {
//     MutexLock lock(&mutex_);
//     ready_.Wait(lock, [&]() REQUIRES(mutex_) { return !jobs_.empty(); });
//     ...
//   }
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "core/thread_annotations.h"

namespace bionic {

class CAPABILITY("mutex") Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() ACQUIRE() { mutex_.lock(); }
  void Unlock() RELEASE() { mutex_.unlock(); }
  // Documents (and tells the analysis) that the caller holds this mutex; checks nothing.
  void AssertHeld() const ASSERT_CAPABILITY(this) {}

 private:
  friend class CondVar;
  std::mutex mutex_;
};

// Holds a Mutex from construction to the end of the scope; Unlock and Lock in between let a
// thread drop it around slow work.
class SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex* mutex) ACQUIRE(mutex) : mutex_(mutex) { mutex_->Lock(); }
  ~MutexLock() RELEASE() {
    if (held_) mutex_->Unlock();
  }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

  void Unlock() RELEASE() {
    mutex_->Unlock();
    held_ = false;
  }
  void Lock() ACQUIRE() {
    mutex_->Lock();
    held_ = true;
  }

 private:
  friend class CondVar;
  Mutex* const mutex_;
  bool held_ = true;
};

// A condition variable waited on with a MutexLock held; the mutex is held again when a wait
// returns. A predicate passed to a wait runs with the mutex held: annotate its lambda
// REQUIRES(the mutex) when it reads guarded members.
class CondVar {
 public:
  void Wait(MutexLock& lock) {
    Native(lock, [&](auto& l) { cv_.wait(l); });
  }
  template <typename Predicate>
  void Wait(MutexLock& lock, Predicate done) {
    Native(lock, [&](auto& l) { cv_.wait(l, done); });
  }
  // False when `timeout` passed with `done` still false.
  template <typename Rep, typename Period, typename Predicate>
  bool WaitFor(MutexLock& lock, const std::chrono::duration<Rep, Period>& timeout, Predicate done) {
    bool result = false;
    Native(lock, [&](auto& l) { result = cv_.wait_for(l, timeout, done); });
    return result;
  }
  // Waits up to `timeout` or until signalled (spurious wake-ups included).
  template <typename Rep, typename Period>
  void WaitFor(MutexLock& lock, const std::chrono::duration<Rep, Period>& timeout) {
    Native(lock, [&](auto& l) { cv_.wait_for(l, timeout); });
  }
  void Signal() { cv_.notify_one(); }
  void SignalAll() { cv_.notify_all(); }

 private:
  // Runs `wait` on the std::unique_lock that `lock` stands for, leaving `lock` owning it.
  template <typename Wait>
  void Native(MutexLock& lock, Wait wait) {
    std::unique_lock<std::mutex> native(lock.mutex_->mutex_, std::adopt_lock);
    wait(native);
    native.release();
  }
  std::condition_variable cv_;
};

}  // namespace bionic
