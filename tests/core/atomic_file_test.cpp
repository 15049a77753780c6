#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support/file_contents.h"

namespace bionic {
namespace {

namespace fs = std::filesystem;

// Threads of one process share a pid: each write still has a temporary of its own, so every
// one succeeds and the file ends whole, as one of the writers wrote it.
TEST(AtomicFile, ConcurrentWritersOfOneFileAllSucceedAndLeaveItWhole) {
  const fs::path dir = fs::path(::testing::TempDir()) / "bionic_atomic_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = dir / "study.json";
  constexpr int kThreads = 4;
  constexpr int kWrites = 200;
  std::vector<int> failures(kThreads, 0);
  std::vector<std::thread> writers;
  for (int t = 0; t < kThreads; ++t) {
    writers.emplace_back([&, t] {
      const std::string content(4096, static_cast<char>('a' + t));
      for (int i = 0; i < kWrites; ++i) {
        if (!WriteFileAtomically(path.string(), content).ok()) ++failures[t];
      }
    });
  }
  for (std::thread& w : writers) w.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(failures[t], 0) << "writer " << t;
  const std::string last = testing::Slurp(path);
  ASSERT_EQ(last.size(), 4096u);
  EXPECT_EQ(last, std::string(4096, last[0]));
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1u) << "a temporary was left behind";
}

}  // namespace
}  // namespace bionic
