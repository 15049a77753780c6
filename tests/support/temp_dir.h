// A fresh folder for the running test. ctest runs each test as its own process, two at a time,
// so a folder named only after the file would be shared (and removed) by tests of one fixture
// running at once; this one is named after the test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace bionic::testing {

inline std::filesystem::path TestTempDir(const std::string& prefix) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = prefix;
  if (test != nullptr) name += std::string("_") + test->test_suite_name() + "_" + test->name();
  for (char& c : name) {
    if (c == '/') c = '_';  // parameterised tests' names
  }
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace bionic::testing
