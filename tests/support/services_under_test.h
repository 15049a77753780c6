// The recorder, kriging and planner as processes of the `bionic` executable on a private DDS
// domain (loopback only), stopped when the object goes: what an HTTP test through the gateway
// needs behind it; each can be killed and started again. Needs BIONIC_EXE defined to the
// executable's path.
#pragma once

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/subprocess.h"

namespace bionic::testing {

struct ServicesUnderTest {
  enum Index { kRecorder = 0, kKriging = 1, kPlanner = 2 };
  // Logs and the recorder's store go to `dir`; `kriging_id` names the kriging instance;
  // `extra_env` is added to every service's environment (NAME=value).
  ServicesUnderTest(int domain, const std::filesystem::path& dir, const std::string& kriging_id,
                    const std::vector<std::string>& planner_args = {},
                    const std::vector<std::string>& extra_env = {})
      : env_({"BIONIC_DOMAIN_ID=" + std::to_string(domain), "BIONIC_DDS_LOCALHOST=1"}), dir_(dir) {
    env_.insert(env_.end(), extra_env.begin(), extra_env.end());
    std::vector<std::string> planner = {BIONIC_EXE, "planner"};
    planner.insert(planner.end(), planner_args.begin(), planner_args.end());
    args_ = {{BIONIC_EXE, "recorder", "--store", (dir / "store.sqlite").string()},
             {BIONIC_EXE, "kriging", "--id", kriging_id},
             planner};
    for (size_t i = 0; i < args_.size(); ++i) {
      processes.emplace_back();
      Start(i);
    }
  }
  ~ServicesUnderTest() {
    for (auto& p : processes) {
      if (p) p->Stop(SIGTERM, std::chrono::seconds(10));
    }
  }
  // Kills service `i` at once (SIGKILL: no goodbye, no flush), as a crash would.
  void Kill(size_t i) { processes[i]->Stop(SIGKILL, std::chrono::seconds(10)); }
  // Starts service `i` (again) with the same arguments; each start has its own log.
  void Start(size_t i) {
    const std::string log =
        (dir_ / (args_[i][1] + "." + std::to_string(++starts_[i]) + ".log")).string();
    processes[i] = std::make_unique<Subprocess>(args_[i], env_, log);
    EXPECT_TRUE(processes[i]->started()) << args_[i][1];
  }
  std::vector<std::unique_ptr<Subprocess>> processes;

 private:
  std::vector<std::string> env_;
  std::filesystem::path dir_;
  std::vector<std::vector<std::string>> args_;
  int starts_[3] = {0, 0, 0};
};

}  // namespace bionic::testing
