#include "gateway/stream_counter.h"

namespace bionic::gateway {

StatusOr<std::shared_ptr<void>> StreamCounter::Acquire(const std::string& session_id,
                                                       const std::string& agent_id) {
  const std::string key = session_id + "/" + agent_id;
  MutexLock lock(&mutex_);
  if (open_ >= max_total_) {
    return Status::Unavailable("the gateway has the most event streams it serves (" +
                               std::to_string(max_total_) + "); try again shortly");
  }
  int& session_used = by_session_[session_id];
  if (session_used >= per_session_total_) {
    return Status::ResourceExhausted("this session has the most event streams it may hold (" +
                                     std::to_string(per_session_total_) +
                                     "); close other pages of it");
  }
  const int limit = agent_id.empty() ? per_session_ : per_agent_;
  int& used = by_key_[key];
  if (used >= limit) {
    return Status::ResourceExhausted(std::string(
        agent_id.empty()
            ? "this session has the most dashboard event streams (" + std::to_string(limit) + ")"
            : "this agent has the most event streams (" + std::to_string(limit) +
                  "); close another page"));
  }
  ++used;
  ++session_used;
  ++open_;
  // The handle is held by the stream's content provider, which httplib destroys with the
  // response: the slot is freed however the stream ends.
  return std::shared_ptr<void>(nullptr,
                               [this, session_id, key](void*) { Release(session_id, key); });
}

void StreamCounter::Release(const std::string& session_id, const std::string& key) {
  MutexLock lock(&mutex_);
  --open_;
  auto session = by_session_.find(session_id);
  if (session != by_session_.end() && --session->second <= 0) by_session_.erase(session);
  auto found = by_key_.find(key);
  if (found != by_key_.end() && --found->second <= 0) by_key_.erase(found);
}

int StreamCounter::open() const {
  MutexLock lock(&mutex_);
  return open_;
}

}  // namespace bionic::gateway
