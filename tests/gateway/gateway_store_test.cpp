// The gateway's journal under concurrent writers: group commit must neither lose nor double a
// reading, and must tell each caller whether its reading was new.
#include "gateway/gateway_store.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "services/test_session.h"

namespace bionic::gateway {
namespace {

namespace fs = std::filesystem;

TEST(GatewayStore, ConcurrentJournalWritesAreEachStoredOnce) {
  const fs::path dir = fs::path(::testing::TempDir()) / "bionic_gateway_store_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto store = GatewayStore::Open((dir / "gateway.sqlite").string());
  ASSERT_TRUE(store.ok()) << store.status().ToString();

  // 8 threads, 60 readings each; every reading id is written by two threads.
  constexpr int kThreads = 8, kEach = 60;
  std::atomic<int> created{0}, already{0}, failed{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < kEach; ++k) {
        const std::string id = "r-" + std::to_string((t / 2) * kEach + k);
        auto r = store->Journal(testing::IdOnlyReading(id), "hash-" + id);
        if (!r.ok()) {
          ++failed;
        } else {
          (*r ? created : already)++;
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  const int distinct = kThreads / 2 * kEach;
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(created, distinct);
  EXPECT_EQ(already, distinct);
  auto entries = store->JournalEntries();
  ASSERT_TRUE(entries.ok());
  EXPECT_EQ(entries->size(), static_cast<size_t>(distinct));
  EXPECT_EQ(*store->PendingCount(), distinct);

  for (const JournalEntry& e : *entries) {
    EXPECT_EQ(e.content_hash, "hash-" + e.reading.measurement_id());
  }

  std::vector<std::pair<std::string, std::string>> acked;
  for (int k = 0; k < distinct; k += 2) acked.emplace_back("s-1", "r-" + std::to_string(k));
  ASSERT_TRUE(store->MarkAcknowledged(acked).ok());
  EXPECT_EQ(*store->PendingCount(), distinct / 2);

  // Reopened, the journal holds the same.
  store = StatusOr<GatewayStore>(Status::Internal("closed"));
  auto reopened = GatewayStore::Open((dir / "gateway.sqlite").string());
  ASSERT_TRUE(reopened.ok());
  EXPECT_EQ(reopened->JournalEntries()->size(), static_cast<size_t>(distinct));
}

}  // namespace
}  // namespace bionic::gateway
