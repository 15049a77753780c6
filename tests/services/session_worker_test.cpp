// A session's worker thread: a job runs off the caller's thread, the caller learns when it is
// done, and nothing is torn down under a running job.
#include "kriging/session_worker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "core/thread_priority.h"

namespace bionic::kriging {
namespace {

// A gate a job waits at until the test opens it.
class Gate {
 public:
  void Open() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      open_ = true;
    }
    changed_.notify_all();
  }
  void Pass() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return open_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool open_ = false;
};

TEST(SessionWorker, AJobRunsOffTheCallersThreadAndIsCollectedOnce) {
  std::atomic<int> woken{0};
  SessionWorker worker([&] { ++woken; });
  EXPECT_TRUE(worker.idle());
  Gate gate;
  std::atomic<int> runs{0};
  worker.Start([&] {
    gate.Pass();
    ++runs;
  });
  // Held at the gate: handed over, not done.
  EXPECT_FALSE(worker.idle());
  EXPECT_FALSE(worker.finished());
  gate.Open();
  worker.Wait();
  EXPECT_TRUE(worker.finished());
  EXPECT_EQ(runs.load(), 1);
  worker.Collect();
  EXPECT_TRUE(worker.idle());
  EXPECT_FALSE(worker.finished());
  // The wake-up ran after the job; wait for it without sleeping a fixed time.
  while (woken.load() == 0) std::this_thread::yield();
  EXPECT_EQ(woken.load(), 1);

  worker.Start([&] { ++runs; });
  worker.Wait();
  EXPECT_EQ(runs.load(), 2);
}

TEST(SessionWorker, GoingAwayWaitsForTheJobInProgress) {
  Gate gate;
  std::atomic<bool> done{false};
  std::thread opener;
  {
    SessionWorker worker({});
    worker.Start([&] {
      gate.Pass();
      done = true;
    });
    opener = std::thread([&] { gate.Open(); });
  }  // the destructor returns only after the job
  EXPECT_TRUE(done.load());
  opener.join();
}

// A long update lowers the worker thread's priority for the updates after it; the caller's
// thread keeps its own.
TEST(SessionWorker, ALongUpdateMakesTheSessionYieldToTheOthers) {
  const int caller_nice = ThisThreadNice();
  SessionWorker worker({});
  int before = -1, after = -1;
  worker.Start([&] {
    before = ThisThreadNice();
    std::this_thread::sleep_for(kHeavySessionWork + std::chrono::milliseconds(10));
  });
  worker.Wait();
  worker.Collect();
  worker.Start([&] { after = ThisThreadNice(); });
  worker.Wait();
  worker.Collect();
  EXPECT_EQ(before, caller_nice);
  EXPECT_EQ(after, std::max(caller_nice, kHeavySessionNice));
  EXPECT_EQ(ThisThreadNice(), caller_nice);
}

}  // namespace
}  // namespace bionic::kriging
