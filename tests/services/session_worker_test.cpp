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

// One long piece of work makes a session heavy; only kLightAfterShortWork telling short pieces
// in a row, each after a pause at least as long, make it light, and a long or a busy one in
// between starts the count again.
TEST(HeavyWork, OneLongPieceMakesASessionHeavyUntilShortOnesInARow) {
  using std::chrono::milliseconds;
  const auto pause = milliseconds(100);
  HeavyWork work;
  EXPECT_FALSE(work.heavy());
  work.Record(kHeavySessionWork - milliseconds(1), pause);
  EXPECT_FALSE(work.heavy());
  work.Record(kHeavySessionWork, pause);
  EXPECT_TRUE(work.heavy());
  for (int i = 0; i + 1 < kLightAfterShortWork; ++i) work.Record(milliseconds(1), pause);
  work.Record(milliseconds(1), pause, /*telling=*/false);
  EXPECT_TRUE(work.heavy());
  work.Record(kHeavySessionWork * 2, pause);
  for (int i = 0; i + 1 < kLightAfterShortWork; ++i) work.Record(milliseconds(1), pause);
  work.Record(milliseconds(20), milliseconds(1));  // short, but back to back
  for (int i = 0; i + 1 < kLightAfterShortWork; ++i) work.Record(milliseconds(1), pause);
  EXPECT_TRUE(work.heavy());
  work.Record(milliseconds(1), pause);
  EXPECT_FALSE(work.heavy());
}

// Short pieces back to back keep a core busy as a long one does: kBusyPiecesForHeavy of them in
// a row make a session heavy; a pause in between starts the count again.
TEST(HeavyWork, ShortPiecesBackToBackMakeASessionHeavy) {
  using std::chrono::milliseconds;
  HeavyWork work;
  for (int i = 0; i + 1 < kBusyPiecesForHeavy; ++i) work.Record(milliseconds(30), milliseconds(2));
  work.Record(milliseconds(30), milliseconds(100));
  for (int i = 0; i + 1 < kBusyPiecesForHeavy; ++i) work.Record(milliseconds(30), milliseconds(2));
  EXPECT_FALSE(work.heavy());
  work.Record(milliseconds(30), milliseconds(2));
  EXPECT_TRUE(work.heavy());
}

// A long update sends the session's later updates to a thread of the lowest priority; a few
// short ones in a row bring them back to the first thread. The caller's thread keeps its own.
TEST(SessionWorker, ALongUpdateMakesTheSessionYieldUntilItsUpdatesAreShortAgain) {
  const int caller_nice = ThisThreadNice();
  SessionWorker worker({});
  struct Priority {
    int nice = -1;
    bool idle_class = false;
  };
  const auto run = [&](std::chrono::milliseconds sleep) {
    Priority p;
    worker.Start([&] {
      p = {ThisThreadNice(), ThisThreadIsIdleClass()};
      std::this_thread::sleep_for(sleep);
    });
    worker.Wait();
    worker.Collect();
    return p;
  };
  const Priority before = run(kHeavySessionWork + std::chrono::milliseconds(10));
  EXPECT_EQ(before.nice, caller_nice);
  EXPECT_FALSE(before.idle_class);
  EXPECT_TRUE(worker.heavy());
  // Short updates with pauses between them, until the session is light again (HeavyWork's test
  // counts them exactly; here a loaded machine may make some look long).
  int heavy_updates = 0;
  for (int i = 0; i < 500 && worker.heavy(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const Priority heavy = run(std::chrono::milliseconds(0));
    EXPECT_TRUE(heavy.idle_class || heavy.nice >= kHeavySessionNice) << i;
    ++heavy_updates;
  }
  EXPECT_FALSE(worker.heavy());
  EXPECT_GE(heavy_updates, kLightAfterShortWork);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const Priority light = run(std::chrono::milliseconds(0));
  EXPECT_EQ(light.nice, caller_nice);
  EXPECT_FALSE(light.idle_class);
  EXPECT_EQ(ThisThreadNice(), caller_nice);
  EXPECT_FALSE(ThisThreadIsIdleClass());
}

}  // namespace
}  // namespace bionic::kriging
