// A writer of one of T's instances each, made on the instance's first sample, so that each
// writer's history holds its instance's newest sample alone.
//
// Why: with one writer for every instance of a state topic (keep one sample per instance), a
// quiet instance's sample stays far back in the history while busy ones replace theirs. The
// sequence numbers between are holes, and a Fast DDS 2.9 writer sends a GAP of every hole again
// and again while samples are in flight; each reader walks every sequence number of it, taking
// a lock that asks the kernel for its thread id each time. Beside a session whose maps stopped,
// every map of a busy one makes that GAP longer, so the readers' time on GAPs grows without bound.
// A writer per instance has no holes.
//
//   auto* maps = pump.MakeInstanceWriters<msg::MapEstimate>(
//       [](const msg::MapEstimate& m) { return m.session_id(); }, 256);
//   (void)maps->Write(map);  // on the session's own writer, made now if it has none
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "dds/participant.h"

namespace bionic::dds {

template <typename T>
class InstanceWriters {
 public:
  using KeyOf = std::function<std::string(const T&)>;

  // `key_of` names a sample's instance (its key fields); at most `max_instances` writers live
  // at once. `in_loop`: a ServicePump flushes them, so a held operation never blocks
  // (Writer::set_wait_before_holding).
  InstanceWriters(Participant& participant, KeyOf key_of, size_t max_instances,
                  bool in_loop = false)
      : participant_(participant),
        key_of_(std::move(key_of)),
        max_instances_(max_instances),
        in_loop_(in_loop) {}
  InstanceWriters(const InstanceWriters&) = delete;
  InstanceWriters& operator=(const InstanceWriters&) = delete;

  // Writer::Write on the instance's writer; ResourceExhausted when `max_instances` other
  // instances have writers, or why DDS could not make one.
  Status Write(const T& sample) {
    StatusOr<Writer<T>*> writer = WriterFor(key_of_(sample));
    if (!writer.ok()) return writer.status();
    return (*writer)->Write(sample);
  }
  // Writer::Unregister on the instance's writer (readers see the instance without writers,
  // late joiners no longer get it), which then goes once every reader has acknowledged that, or
  // after `kRetireMs` (a reader that died). NotFound when the instance has no writer here. A
  // later sample of the instance gets a new writer.
  Status Unregister(const T& key_sample) {
    auto found = writers_.find(key_of_(key_sample));
    if (found == writers_.end()) {
      return Status::NotFound("no writer of instance " + key_of_(key_sample));
    }
    const Status status = found->second->Unregister(key_sample);
    retiring_.push_back({std::move(found->second), Clock::now() + Millis(kRetireMs)});
    writers_.erase(found);
    return status;
  }
  // Writer::Flush on each, and the unregistered ones that are done go; returns how many
  // operations are still held.
  size_t Flush() {
    size_t held = 0;
    for (auto& [key, writer] : writers_) held += writer->Flush();
    const auto now = Clock::now();
    for (auto it = retiring_.begin(); it != retiring_.end();) {
      const size_t left = it->writer->Flush();
      if ((left == 0 && it->writer->WaitForAcknowledgments(Millis(0)).ok()) || now > it->until) {
        guids_.erase(it->writer->guid());
        it = retiring_.erase(it);
        continue;
      }
      held += left;
      ++it;
    }
    return held;
  }
  // Whether a sample came from one of these writers (SampleMeta::writer_guid).
  bool Owns(const std::string& guid) const { return guids_.count(guid) > 0; }
  // Instances with a writer (not counting unregistered ones still going).
  size_t size() const { return writers_.size(); }

 private:
  using Clock = std::chrono::steady_clock;
  // An unregistered instance's writer waits at most this long (ms) for its readers: about a
  // participant's lease, after which a reader that did not answer is gone.
  static constexpr int64_t kRetireMs = 10000;
  struct Retiring {
    std::unique_ptr<Writer<T>> writer;
    Clock::time_point until;
  };

  StatusOr<Writer<T>*> WriterFor(const std::string& key) {
    if (auto found = writers_.find(key); found != writers_.end()) return found->second.get();
    if (writers_.size() + retiring_.size() >= max_instances_) {
      return Status::ResourceExhausted("already " + std::to_string(max_instances_) +
                                       " instances with a writer of their own; not " + key);
    }
    auto writer = participant_.CreateWriter<T>();
    if (!writer.ok()) return writer.status();
    if (in_loop_) (*writer)->set_wait_before_holding(Millis(0));
    Writer<T>* raw = writer->get();
    guids_.insert(raw->guid());
    writers_.emplace(key, std::move(*writer));
    return raw;
  }

  Participant& participant_;
  const KeyOf key_of_;
  const size_t max_instances_;
  const bool in_loop_;
  std::map<std::string, std::unique_ptr<Writer<T>>> writers_;
  std::vector<Retiring> retiring_;
  std::set<std::string> guids_;
};

}  // namespace bionic::dds
