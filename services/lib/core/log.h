// A one-line, thread-safe logger for services and the CLI. Lines go to stderr as
//   2026-12-15T01:35:41.123Z I kriging: message
// so that a process supervisor or `docker compose logs` can interleave them.
#pragma once

#include <sstream>
#include <string>

namespace bionic {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

// The threshold comes from BIONIC_LOG_LEVEL (debug, info, warning, error); info by default.
LogLevel MinLogLevel();
void SetMinLogLevel(LogLevel level);
// The name printed on every line, e.g. the service name.
void SetLogComponent(const std::string& component);
void WriteLogLine(LogLevel level, const std::string& text);

class LogMessage {
 public:
  explicit LogMessage(LogLevel level) : level_(level) {}
  ~LogMessage() { WriteLogLine(level_, stream_.str()); }
  std::ostream& stream() { return stream_; }

 private:
  LogLevel level_;
  std::ostringstream stream_;
};

}  // namespace bionic

// A `for` rather than an `if`, so that `if (x) BIONIC_LOG(Info) << …; else …` binds as written.
#define BIONIC_LOG(level)                                                              \
  for (bool bionic_log_on__ = ::bionic::LogLevel::k##level >= ::bionic::MinLogLevel(); \
       bionic_log_on__; bionic_log_on__ = false)                                       \
  ::bionic::LogMessage(::bionic::LogLevel::k##level).stream()
