// A one-line, thread-safe logger for services and the CLI. Lines go to stderr as
//   YYYY-MM-DDThh:mm:ss.mmmZ I kriging: message
// (UTC time; D, I, W or E for the level; the component; the text), so that a process supervisor
// or `docker compose logs` can interleave them.
//
//   SetLogComponent("kriging");                       // once, in main
//   BIONIC_LOG(Info) << "serving on domain " << domain_id;
//   BIONIC_LOG(Error) << "publishing map: " << status.ToString();
//
// The level is one of Debug, Info, Warning, Error. A line below the threshold costs one atomic
// load: its `<<` operands are not evaluated. A line is written whole when its statement ends,
// and lines from several threads never mix.
#pragma once

#include <sstream>
#include <string>

namespace bionic {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

// The threshold: lines below it are dropped. It starts from BIONIC_LOG_LEVEL (debug, info,
// warning, error; any other value, or none, means info), read at the first call.
LogLevel MinLogLevel();
// Replaces the threshold for the whole process; thread-safe.
void SetMinLogLevel(LogLevel level);
// The name printed on every line, e.g. the service name; "bionic" until set. Thread-safe.
void SetLogComponent(const std::string& component);
// Writes one line at `level`, whatever the threshold (BIONIC_LOG is the way to log).
void WriteLogLine(LogLevel level, const std::string& text);

// The line BIONIC_LOG builds: collects the stream and writes it when destroyed, at the end of
// the statement. Not for direct use.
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
