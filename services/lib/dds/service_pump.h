// The loop every service node runs, written once: its endpoints are created and checked in one
// place, each reader's samples go to the handler given for its topic, periodic work runs on its
// period, and the loop sleeps until data arrives (or the next period is due). A node is then
// only its wiring: which topics, which handlers, which periods.
//
//   dds::ServicePump pump(participant);
//   auto* heartbeats = pump.MakeWriter<msg::ServiceStatus>();
//   pump.On<msg::Measurement>([&](dds::Received<msg::Measurement>& s) { ... });
//   pump.Every(std::chrono::seconds(1), [&] { ... heartbeat ... });
//   if (!pump.status().ok()) return pump.status();   // optional: fail before starting work
//   BIONIC_RETURN_IF_ERROR(pump.Run(stop));
//
// One turn: wait (for data, a Wake, or the next due period; at most `idle`), then every
// reader's samples in the order of the On calls, then each EachTurn function, then the
// writers' held operations (Writer::Flush: paced topics), then each Every function that is
// due. While a writer holds an operation, turns come at least every 10 ms. Everything runs on the
// thread that calls Run, so these functions share the node's state without locks; Wake is the one
// call meant for other threads (a worker whose result is ready). The endpoints belong to the pump
// and go with it; the Participant must outlive it.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dds/instance_writers.h"
#include "dds/participant.h"
#include "dds/wakeup.h"
#include "node/instance_tracker.h"
#include "node/settle.h"

namespace bionic::dds {

// Set it up (On, MakeWriter, Every, EachTurn) on one thread, then Run it on that thread.
class ServicePump {
 public:
  using Clock = std::chrono::steady_clock;

  // Makes its endpoints on `participant`, which must outlive the pump.
  explicit ServicePump(Participant& participant) : participant_(participant) {}

  // A reader of T whose samples (notifications without data included: check meta.valid_data)
  // go to `handler`, topic by topic in the order of the On calls. A turn takes up to 4096
  // samples per reader (Reader::Take); the rest wait for a later turn, at most `idle` later. The
  // reader is returned for what else the node asks of it (matched writers, lost writers); null if
  // it could not be made, and Run then returns why. `role` chooses the reader's history (qos.h).
  template <typename T>
  Reader<T>* On(std::function<void(Received<T>&)> handler, ReaderRole role = ReaderRole::kLatest) {
    auto reader = participant_.CreateReader<T>(role);
    if (!reader.ok()) {
      Fail(reader.status());
      return nullptr;
    }
    Reader<T>* raw = reader->get();
    raw->SetDataCallback(wakeup_.Callback());
    auto owned = std::shared_ptr<Reader<T>>(std::move(*reader));
    drains_.push_back([owned, handler = std::move(handler)] {
      for (auto& sample : owned->Take()) handler(sample);
    });
    return raw;
  }

  // A writer of T, owned by the pump; null if it could not be made (Run then says why).
  template <typename T>
  Writer<T>* MakeWriter() {
    auto writer = participant_.CreateWriter<T>();
    if (!writer.ok()) {
      Fail(writer.status());
      return nullptr;
    }
    Writer<T>* raw = writer->get();
    raw->set_wait_before_holding(Millis(0));  // the loop flushes; it must never block on a reader
    own_writers_.insert(raw->guid());
    flushes_.push_back([raw] { return raw->Flush(); });
    writers_.push_back(std::shared_ptr<void>(std::move(*writer)));
    return raw;
  }

  // Writers of T, one per instance (instance_writers.h: a state topic whose instances change at
  // different rates), owned and flushed by the pump like MakeWriter's.
  template <typename T>
  InstanceWriters<T>* MakeInstanceWriters(typename InstanceWriters<T>::KeyOf key_of,
                                          size_t max_instances) {
    auto writers = std::make_shared<InstanceWriters<T>>(participant_, std::move(key_of),
                                                        max_instances, /*in_loop=*/true);
    InstanceWriters<T>* raw = writers.get();
    flushes_.push_back([raw] { return raw->Flush(); });
    instance_writers_.push_back([raw](const std::string& guid) { return raw->Owns(guid); });
    writers_.push_back(std::shared_ptr<void>(std::move(writers)));
    return raw;
  }

  // Whether a sample came from one of the pump's own writers: what a node published (a map,
  // a heartbeat, a mirrored reading) comes back to its own readers of the topic.
  bool FromOwnWriter(const SampleMeta& meta) const {
    if (own_writers_.count(meta.writer_guid) > 0) return true;
    return std::any_of(instance_writers_.begin(), instance_writers_.end(),
                       [&](const auto& owns) { return owns(meta.writer_guid); });
  }

  // `fn` runs after the handlers of a turn once `period` has passed since it last ran (the
  // first turn runs it). Due(i), for the i-th Every, asks for an early run on the next turn.
  void Every(Clock::duration period, std::function<void()> fn) {
    periodic_.push_back({period, Clock::time_point(), std::move(fn), false, false});
  }
  // Marks the `index`-th Every (0-based, in the order given) as due at the next turn; an index
  // past the last is ignored. From the Run thread (a handler) or before Run; not thread-safe.
  void Due(size_t index) {
    if (index < periodic_.size()) periodic_[index].due = true;
  }
  // `fn` runs after the handlers of every turn.
  void EachTurn(std::function<void()> fn) { each_turn_.push_back(std::move(fn)); }
  // Starts a turn now rather than at the next sample or period; safe from any thread.
  void Wake() { wakeup_.Notify(); }
  // The next turn starts by `deadline` at the latest (work the node held until then); from the
  // Run thread (a handler or per-turn work) or before Run. Only the next turn's wait is
  // shortened: work held longer asks again each turn.
  void TurnBy(Clock::time_point deadline) { turn_by_ = std::min(turn_by_, deadline); }

  // Why the first endpoint that could not be made failed, else Ok.
  const Status& status() const { return status_; }

  // Turns until `stop()`: wait for data (at most `idle`, less when a period is due sooner),
  // handle it, then the per-turn and periodic work. `stop` is asked before each turn, so the
  // loop ends within about `idle` of it turning true (a signal's flag, a test's condition).
  // Returns status() at once when an endpoint could not be made, else Ok once stopped. It may
  // be run again.
  Status Run(const std::function<bool()>& stop,
             Clock::duration idle = std::chrono::milliseconds(100)) {
    if (!status_.ok()) return status_;
    while (!stop()) {
      // Rounded up: a turn a fraction of a millisecond early would find its period or its
      // deadline not yet due and turn again at once.
      wakeup_.Wait(std::chrono::ceil<std::chrono::milliseconds>(NextWait(idle)));
      turn_by_ = Clock::time_point::max();
      for (const auto& drain : drains_) drain();
      for (const auto& fn : each_turn_) fn();
      held_ = 0;
      for (const auto& flush : flushes_) held_ += flush();
      const auto now = Clock::now();
      for (Periodic& p : periodic_) {
        if (!p.due && p.ran && now - p.last < p.period) continue;
        p.due = false;
        p.ran = true;
        p.last = now;
        p.fn();
      }
    }
    return Status::Ok();
  }

 private:
  struct Periodic {
    Clock::duration period;
    Clock::time_point last;
    std::function<void()> fn;
    bool due;
    bool ran;  // once: the first turn runs it
  };
  void Fail(const Status& s) {
    if (status_.ok()) status_ = s;
  }
  // Fast DDS 2.9 has no callback for an acknowledgment, so a held operation is retried on a
  // short period: it goes out within this long of its instance's acknowledgment.
  static constexpr Clock::duration kHeldRetry = std::chrono::milliseconds(10);
  Clock::duration NextWait(Clock::duration idle) const {
    Clock::duration wait = held_ > 0 ? std::min(idle, kHeldRetry) : idle;
    const auto now = Clock::now();
    if (turn_by_ != Clock::time_point::max()) {
      wait = std::min(wait, std::max(Clock::duration::zero(), turn_by_ - now));
    }
    for (const Periodic& p : periodic_) {
      if (p.due || !p.ran) return Clock::duration::zero();
      wait = std::min(wait, std::max(Clock::duration::zero(), p.last + p.period - now));
    }
    return wait;
  }

  Participant& participant_;
  Wakeup wakeup_;
  Clock::time_point turn_by_ = Clock::time_point::max();
  Status status_;
  std::vector<std::function<void()>> drains_;
  std::vector<std::shared_ptr<void>> writers_;
  std::vector<std::function<size_t()>> flushes_;  // each writer's Flush
  size_t held_ = 0;                               // operations the writers held last turn
  std::set<std::string> own_writers_;             // their GUIDs
  // Each MakeInstanceWriters's test of a GUID: its writers come and go.
  std::vector<std::function<bool(const std::string&)>> instance_writers_;
  std::vector<Periodic> periodic_;
  std::vector<std::function<void()>> each_turn_;
};

}  // namespace bionic::dds
