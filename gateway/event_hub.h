// Fan-out of Server-Sent Events: every event gets a rising id and is kept in a bounded ring,
// so a client reconnecting with Last-Event-ID gets what it missed (or, when that has left the
// ring, a fresh snapshot). Waiting streams block on their own condition variable, woken only
// by an event they accept.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <vector>
#include "core/mutex.h"

namespace bionic::gateway {

struct Event {
  uint64_t id = 0;
  std::string session_id;
  std::string type;             // "goal", "map", "session", "agents", "reading"
  std::string agent_id;         // for "goal": only that agent's stream; empty: everyone
  bool dashboard_only = false;  // "agents", "reading": only join/admin streams
  std::string data;             // JSON
};

// Who a stream is for.
struct StreamFilter {
  std::string session_id;
  std::string agent_id;  // empty for the dashboard (join or admin token)
  bool Accepts(const Event& e) const;
};

class EventHub {
 public:
  // `first_id`: ids start above it (the gateway uses its start time, so ids keep rising
  // across restarts and an old Last-Event-ID is recognised as old).
  explicit EventHub(uint64_t first_id, size_t capacity = 4096);

  uint64_t Publish(Event event);
  // Events after `after_id` for `filter`, waiting up to `timeout` for one. Sets *gap when
  // events after `after_id` were already dropped from the ring (the caller sends a snapshot).
  std::vector<Event> Next(const StreamFilter& filter, uint64_t after_id,
                          std::chrono::milliseconds timeout, bool* gap);
  uint64_t last_id() const;
  // Streams blocked in Next right now.
  size_t waiting() const;
  // Wakes every waiting stream (at shutdown).
  void Close();
  bool closed() const;

 private:
  struct Waiter {
    const StreamFilter* filter = nullptr;
    CondVar wake;
    bool woken = false;
  };
  // Appends the events after `after_id` that `filter` accepts.
  void Collect(const StreamFilter& filter, uint64_t after_id, std::vector<Event>* out) const
      REQUIRES(mutex_);

  mutable Mutex mutex_;
  // Streams blocked in Next; a Waiter's `woken` too is read and written with mutex_ held.
  std::vector<Waiter*> waiters_ GUARDED_BY(mutex_);
  std::deque<Event> ring_ GUARDED_BY(mutex_);
  size_t capacity_;
  uint64_t next_id_ GUARDED_BY(mutex_);
  bool closed_ GUARDED_BY(mutex_) = false;
};

// "id: N\nevent: TYPE\ndata: JSON\n\n"
std::string FormatEvent(const Event& e);

}  // namespace bionic::gateway
