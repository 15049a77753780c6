#include "gateway/event_hub.h"

#include <algorithm>

namespace bionic::gateway {

bool StreamFilter::Accepts(const Event& e) const {
  if (e.session_id != session_id) return false;
  if (!e.agent_id.empty() && e.agent_id != agent_id) return false;
  if (e.dashboard_only && !agent_id.empty()) return false;
  return true;
}

EventHub::EventHub(uint64_t first_id, size_t capacity)
    : capacity_(capacity), next_id_(first_id + 1) {}

uint64_t EventHub::Publish(Event event) {
  MutexLock lock(&mutex_);
  const uint64_t id = event.id = next_id_++;
  // Only the streams this event is for wake up: with a hundred phones, a reading for the
  // dashboards does not stir every phone's stream.
  for (Waiter* w : waiters_) {
    if (!w->woken && w->filter->Accepts(event)) {
      w->woken = true;
      w->wake.Signal();
    }
  }
  ring_.push_back(std::move(event));
  while (ring_.size() > capacity_) ring_.pop_front();
  return id;
}

uint64_t EventHub::last_id() const {
  MutexLock lock(&mutex_);
  return next_id_ - 1;
}

size_t EventHub::waiting() const {
  MutexLock lock(&mutex_);
  return waiters_.size();
}

void EventHub::Collect(const StreamFilter& filter, uint64_t after_id,
                       std::vector<Event>* out) const {
  if (ring_.empty() || after_id + 1 >= next_id_) return;
  // Ids in the ring are consecutive: start at the first one after `after_id`.
  const uint64_t first = ring_.front().id;
  for (size_t k = after_id + 1 > first ? after_id + 1 - first : 0; k < ring_.size(); ++k) {
    if (filter.Accepts(ring_[k])) out->push_back(ring_[k]);
  }
}

std::vector<Event> EventHub::Next(const StreamFilter& filter, uint64_t after_id,
                                  std::chrono::milliseconds timeout, bool* gap) {
  MutexLock lock(&mutex_);
  *gap = !ring_.empty() && after_id + 1 < ring_.front().id && after_id < next_id_ - 1;
  std::vector<Event> out;
  Collect(filter, after_id, &out);
  if (!out.empty() || *gap || closed_) return out;
  // Only events newer than what is there now can wake us.
  const uint64_t seen = next_id_ - 1;
  Waiter self;
  self.filter = &filter;
  waiters_.push_back(&self);
  self.wake.WaitFor(lock, timeout, [&]() REQUIRES(mutex_) { return closed_ || self.woken; });
  waiters_.erase(std::find(waiters_.begin(), waiters_.end(), &self));
  if (closed_) return {};
  Collect(filter, seen, &out);
  return out;
}

void EventHub::Close() {
  MutexLock lock(&mutex_);
  closed_ = true;
  for (Waiter* w : waiters_) w->wake.Signal();
}

bool EventHub::closed() const {
  MutexLock lock(&mutex_);
  return closed_;
}

std::string FormatEvent(const Event& e) {
  return "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data + "\n\n";
}

}  // namespace bionic::gateway
