// The recorder, kriging and planner as processes of the `bionic` executable on a private DDS
// domain (loopback only), stopped when the object goes: what an HTTP test through the gateway
// needs behind it. Needs BIONIC_EXE defined to the executable's path.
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
  // Logs and the recorder's store go to `dir`; `kriging_id` names the kriging instance.
  ServicesUnderTest(int domain, const std::filesystem::path& dir, const std::string& kriging_id,
                    const std::vector<std::string>& planner_args = {}) {
    const std::vector<std::string> env = {"BIONIC_DOMAIN_ID=" + std::to_string(domain),
                                          "BIONIC_DDS_LOCALHOST=1"};
    std::vector<std::string> planner = {BIONIC_EXE, "planner"};
    planner.insert(planner.end(), planner_args.begin(), planner_args.end());
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{BIONIC_EXE, "recorder", "--store",
                                   (dir / "store.sqlite").string()},
          std::vector<std::string>{BIONIC_EXE, "kriging", "--id", kriging_id}, planner}) {
      processes.push_back(
          std::make_unique<Subprocess>(args, env, (dir / (args[1] + ".log")).string()));
      EXPECT_TRUE(processes.back()->started()) << args[1];
    }
  }
  ~ServicesUnderTest() {
    for (auto& p : processes) p->Stop(SIGTERM, std::chrono::seconds(10));
  }
  std::vector<std::unique_ptr<Subprocess>> processes;
};

}  // namespace bionic::testing
