// The event streams open at once, counted across both listeners, so that every stream holds a
// slot that its end frees, and no agent, session or client takes them all.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "core/mutex.h"
#include "core/status.h"

namespace bionic::gateway {

// Open event streams, counted across both listeners: at most `max_total`, `per_agent` per
// agent and `per_session_dashboards` join/admin streams per session.
class StreamCounter {
 public:
  // `per_session_total`: all streams of one session (its people's and its dashboards'), so that
  // whoever holds one join token cannot take the streams of every other session.
  StreamCounter(int max_total, int per_agent, int per_session_dashboards, int per_session_total)
      : max_total_(max_total),
        per_agent_(per_agent),
        per_session_(per_session_dashboards),
        per_session_total_(per_session_total) {}
  // A slot held while the returned handle lives, or ResourceExhausted.
  StatusOr<std::shared_ptr<void>> Acquire(const std::string& session_id,
                                          const std::string& agent_id);
  int open() const;
  int max_total() const { return max_total_; }

 private:
  void Release(const std::string& session_id, const std::string& key);
  const int max_total_, per_agent_, per_session_, per_session_total_;
  mutable Mutex mutex_;
  int open_ GUARDED_BY(mutex_) = 0;
  // "session/agent", or "session/" for dashboards
  std::map<std::string, int> by_key_ GUARDED_BY(mutex_);
  std::map<std::string, int> by_session_ GUARDED_BY(mutex_);
};

}  // namespace bionic::gateway
