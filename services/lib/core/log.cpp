#include "core/log.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>

namespace bionic {
namespace {

LogLevel LevelFromEnvironment() {
  const char* value = std::getenv("BIONIC_LOG_LEVEL");
  if (value == nullptr) return LogLevel::kInfo;
  const std::string v(value);
  if (v == "debug") return LogLevel::kDebug;
  if (v == "warning") return LogLevel::kWarning;
  if (v == "error") return LogLevel::kError;
  return LogLevel::kInfo;
}

std::atomic<int>& Threshold() {
  static std::atomic<int> threshold{static_cast<int>(LevelFromEnvironment())};
  return threshold;
}

std::mutex& OutputMutex() {
  static std::mutex mutex;
  return mutex;
}

std::string& Component() {
  static std::string component = "bionic";
  return component;
}

}  // namespace

LogLevel MinLogLevel() { return static_cast<LogLevel>(Threshold().load()); }
void SetMinLogLevel(LogLevel level) { Threshold().store(static_cast<int>(level)); }

void SetLogComponent(const std::string& component) {
  std::lock_guard<std::mutex> lock(OutputMutex());
  Component() = component;
}

void WriteLogLine(LogLevel level, const std::string& text) {
  static const char kLetters[] = {'D', 'I', 'W', 'E'};
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const int millis = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &utc);
  std::lock_guard<std::mutex> lock(OutputMutex());
  std::fprintf(stderr, "%s.%03dZ %c %s: %s\n", stamp, millis, kLetters[static_cast<int>(level)],
               Component().c_str(), text.c_str());
}

}  // namespace bionic
