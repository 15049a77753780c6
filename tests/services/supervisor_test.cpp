// The launcher's supervisor: a child that keeps failing at start is restarted less and less
// often, and every exit says what the child last wrote (which names what failed).
#include "launcher/supervisor.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

namespace bionic::launcher {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

TEST(Supervisor, AChildThatKeepsFailingIsRestartedLessAndLessOftenAndSaysWhy) {
  const fs::path log = fs::path(::testing::TempDir()) / "bionic_supervisor_failing.log";
  fs::remove(log);
  RestartPolicy policy;
  policy.first_delay = std::chrono::milliseconds(40);
  policy.max_delay = std::chrono::milliseconds(160);
  policy.healthy_after = std::chrono::seconds(30);
  Supervisor supervisor(policy);
  supervisor.Add({"broken",
                  {"/bin/sh", "-c", "echo 'cannot open /no/such/dir/store.sqlite' >&2; exit 3"},
                  {},
                  log.string(),
                  true});
  ASSERT_TRUE(supervisor.StartAll().ok());
  std::vector<std::string> lines;
  std::vector<Clock::time_point> restarts;
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (restarts.size() < 5 && Clock::now() < deadline) {
    const size_t before = supervisor.restarts();
    for (std::string& line : supervisor.Poll()) lines.push_back(std::move(line));
    if (supervisor.restarts() > before) restarts.push_back(Clock::now());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(restarts.size(), 5u) << "the child was not restarted five times in 30 s";
  // Each quick exit doubles the wait, up to the maximum: 40, 80, 160, 160 ms between restarts
  // at least (a slow machine only makes the gaps longer).
  const int at_least_ms[] = {80, 160, 160, 160};
  for (size_t k = 1; k < restarts.size(); ++k) {
    const auto gap =
        std::chrono::duration_cast<std::chrono::milliseconds>(restarts[k] - restarts[k - 1]);
    EXPECT_GE(gap.count(), at_least_ms[k - 1]) << "gap " << k;
  }
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.front().find("broken exited with status 3"), std::string::npos) << lines.front();
  EXPECT_NE(lines.front().find("cannot open /no/such/dir/store.sqlite"), std::string::npos)
      << lines.front();
  EXPECT_NE(lines.front().find("restarting in 0.0 s"), std::string::npos) << lines.front();
  EXPECT_NE(lines.back().find("restarting in 0.2 s"), std::string::npos) << lines.back();
  supervisor.StopAll(std::chrono::milliseconds(500));
}

TEST(Supervisor, AChildThatRanForAWhileIsRestartedAfterTheFirstDelayAgain) {
  RestartPolicy policy;
  policy.first_delay = std::chrono::milliseconds(20);
  policy.max_delay = std::chrono::seconds(10);
  policy.healthy_after = std::chrono::milliseconds(200);
  Supervisor supervisor(policy);
  // Runs 300 ms (longer than healthy_after), then exits: never more than the first delay.
  supervisor.Add({"steady", {"/bin/sh", "-c", "sleep 0.3; exit 1"}, {}, "", true});
  ASSERT_TRUE(supervisor.StartAll().ok());
  std::vector<std::string> lines;
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (lines.size() < 3 && Clock::now() < deadline) {
    for (std::string& line : supervisor.Poll()) lines.push_back(std::move(line));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(lines.size(), 3u);
  for (const std::string& line : lines) {
    EXPECT_NE(line.find("restarting in 0.0 s"), std::string::npos) << line;
  }
  supervisor.StopAll(std::chrono::milliseconds(500));
}

}  // namespace
}  // namespace bionic::launcher
