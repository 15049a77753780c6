// The one place where DDS entities are created. A Participant owns a DomainParticipant with
// one publisher and one subscriber; Writer<T> and Reader<T> are typed handles on top of it
// whose topic name and QoS come from topics.h and qos.h, so a process never names a topic or
// sets a QoS itself. T is one of the six IDL types of topics.h; any other does not compile.
//
//   auto participant = Participant::Create(options);           // StatusOr: the domain, the
//   auto writer = (*participant)->CreateWriter<msg::Measurement>();  // transports (DdsOptions)
//   (*writer)->Write(sample);
//
//   auto reader = (*participant)->CreateReader<msg::MapEstimate>();
//   (*reader)->WaitForMatched(1, Millis(5000));                // tests wait for matching,
//   for (auto& r : (*reader)->Take()) if (r.meta.valid_data) Use(r.data);  // never sleep
//
// A service does not loop on Take itself: dds::ServicePump (service_pump.h) takes from its
// readers, hands samples to the service's library and publishes what it returns. Errors come
// back as Status (RetcodeToStatus), never as Fast DDS return codes.
//
// A Participant must outlive the Writers and Readers it created.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "core/log.h"
#include "core/mutex.h"
#include "core/status.h"
#include "dds/dds_options.h"
#include "dds/listeners.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "node/sample_meta.h"

namespace bionic::dds {

using Millis = std::chrono::milliseconds;

// What a reader delivers: samples and their metadata (node/sample_meta.h, free of Fast DDS).
using node::Received;
using node::SampleMeta;

// A writer's or reader's GUID as SampleMeta::writer_guid spells it: "prefix.entity" in hex.
std::string GuidToString(const eprosima::fastrtps::rtps::GUID_t& guid);
// A sample's metadata without Fast DDS types: writer, times, instance state, valid_data.
SampleMeta MetaFrom(const eprosima::fastdds::dds::SampleInfo& info);
// Ok for RETCODE_OK, else a Status whose message names `what` and the return code.
Status RetcodeToStatus(const eprosima::fastrtps::types::ReturnCode_t& code, const char* what);

// A typed DataWriter on T's topic. Made by Participant::CreateWriter; not copyable.
//
// On a paced topic (qos.h, IsPaced) DDS takes an instance's next sample only once every
// matched reader acknowledged its previous one. Until then Write, Dispose and Unregister hold
// the operation here, the newest per instance replacing an older one, and Flush hands held
// operations to DDS once their instance is acknowledged (set_wait_before_holding: a writer
// outside a ServicePump first waits a little): the newest state of every instance still
// reaches every reader, at the pace the slowest reader takes it. A reader that died
// holds its instances back until its participant's lease ends (10 s, participant.cpp).

class Participant;

template <typename T>
class Writer {
 public:
  Writer(Participant* owner, eprosima::fastdds::dds::DataWriter* writer,
         std::unique_ptr<internal::WriterListener> listener)
      : owner_(owner),
        writer_(writer),
        listener_(std::move(listener)),
        paced_(IsPaced(TopicTraits<T>::kId)) {}
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Hands the sample to DDS, or on a paced topic holds it while its instance's previous sample
  // is unacknowledged. Reliable delivery to matched readers follows; use
  // WaitForAcknowledgments to know it happened.
  Status Write(const T& sample) { return Apply(sample, Operation::kWrite); }
  // Marks the sample's instance as disposed (for example an agent that left).
  Status Dispose(const T& key_sample) { return Apply(key_sample, Operation::kDispose); }
  // This writer is done with the sample's instance: readers see it disposed, and once they
  // acknowledge that, the writer's history lets go of it (late joiners no longer get it).
  Status Unregister(const T& key_sample) { return Apply(key_sample, Operation::kUnregister); }
  // Hands to DDS each held operation whose instance every reader has acknowledged; one that
  // DDS refuses for another reason is dropped and logged. Returns how many are still held.
  size_t Flush() {
    MutexLock lock(&held_mutex_);
    for (auto it = held_.begin(); it != held_.end();) {
      if (!Acknowledged(&it->second.sample, it->first)) {
        ++it;
        continue;
      }
      const Status status =
          Outcome(Perform(it->second.sample, it->second.operation), it->second.operation);
      if (!status.ok()) BIONIC_LOG(Warning) << "held operation dropped: " << status.ToString();
      it = held_.erase(it);
    }
    return held_.size();
  }
  // On a paced topic, how long Write, Dispose and Unregister wait for the instance's
  // acknowledgment before they hold the operation: 2 s unless set. A loop that flushes (the
  // ServicePump) sets 0, so that it never blocks; a program that writes and moves on keeps the
  // wait, so that what it wrote goes out without a Flush.
  void set_wait_before_holding(Millis wait) { wait_before_holding_ = wait; }
  // Operations held back by pacing, not yet handed to DDS.
  size_t held() {
    MutexLock lock(&held_mutex_);
    return held_.size();
  }
  // Tells readers this writer is alive (topics with MANUAL_BY_TOPIC liveliness; a write also
  // does).
  Status AssertLiveliness() {
    return RetcodeToStatus(writer_->assert_liveliness(), "assert_liveliness");
  }
  // Waits until every held operation went out and every matched reader acknowledged every
  // sample written so far.
  Status WaitForAcknowledgments(Millis timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    const auto left = [&deadline] {
      return std::max(Millis(0), std::chrono::duration_cast<Millis>(
                                     deadline - std::chrono::steady_clock::now()));
    };
    while (Flush() > 0) {
      if (left() == Millis(0)) return Status::DeadlineExceeded("held samples still wait");
      // Blocks on DDS (no polling) until the first held instance is acknowledged; a copy, so
      // that Write is not blocked meanwhile.
      std::optional<std::pair<Handle, T>> first;
      {
        MutexLock lock(&held_mutex_);
        if (held_.empty()) break;
        first.emplace(held_.begin()->first, held_.begin()->second.sample);
      }
      (void)writer_->wait_for_acknowledgments(&first->second, first->first, ToDuration(left()));
    }
    return RetcodeToStatus(writer_->wait_for_acknowledgments(ToDuration(left())),
                           "wait_for_acknowledgments");
  }
  // True once at least `readers` readers are matched (discovery done), false at the timeout.
  bool WaitForMatched(int readers, Millis timeout) {
    return listener_->matched.WaitFor(readers, timeout);
  }
  int matched_readers() const { return listener_->matched.count(); }
  // This writer's GUID, as readers see it in SampleMeta::writer_guid.
  std::string guid() const { return GuidToString(writer_->guid()); }

 private:
  using Handle = eprosima::fastrtps::rtps::InstanceHandle_t;
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  enum class Operation { kWrite, kDispose, kUnregister };
  struct Held {
    T sample;
    Operation operation;
  };

  static eprosima::fastrtps::Duration_t ToDuration(Millis ms) {
    return eprosima::fastrtps::Duration_t(static_cast<double>(ms.count()) / 1000.0);
  }
  Status Apply(const T& sample, Operation operation) {
    if (!paced_) return Outcome(Perform(sample, operation), operation);
    T* data = const_cast<T*>(&sample);
    Handle handle;
    writer_->get_type().get_key(data, &handle);
    MutexLock lock(&held_mutex_);
    if (!Acknowledged(data, handle) &&
        (wait_before_holding_ == Millis(0) ||
         writer_->wait_for_acknowledgments(data, handle, ToDuration(wait_before_holding_)) ==
             ReturnCode::RETCODE_TIMEOUT)) {
      held_.insert_or_assign(handle, Held{sample, operation});
      return Status::Ok();
    }
    held_.erase(handle);  // superseded by this operation
    return Outcome(Perform(sample, operation), operation);
  }
  // Whether every matched reader has acknowledged the instance's samples; true for an instance
  // this writer does not hold (never written, or let go).
  bool Acknowledged(T* data, const Handle& handle) {
    return writer_->wait_for_acknowledgments(data, handle, eprosima::fastrtps::Duration_t(0, 0)) !=
           ReturnCode::RETCODE_TIMEOUT;
  }
  ReturnCode Perform(const T& sample, Operation operation) {
    T* data = const_cast<T*>(&sample);
    switch (operation) {
      case Operation::kWrite:
        return writer_->write(data, eprosima::fastdds::dds::HANDLE_NIL);
      case Operation::kDispose:
        return writer_->dispose(data, eprosima::fastdds::dds::HANDLE_NIL);
      case Operation::kUnregister:
        return writer_->unregister_instance(data, eprosima::fastdds::dds::HANDLE_NIL);
    }
    return ReturnCode::RETCODE_BAD_PARAMETER;
  }
  // Ok, or a Status naming the operation and the topic.
  Status Outcome(const ReturnCode& code, Operation operation) const {
    if (code == ReturnCode::RETCODE_OK) return Status::Ok();
    const char* name = operation == Operation::kWrite     ? "write"
                       : operation == Operation::kDispose ? "dispose"
                                                          : "unregister_instance";
    return RetcodeToStatus(code,
                           (std::string(name) + " on " + writer_->get_topic()->get_name()).c_str());
  }

  Participant* owner_;
  eprosima::fastdds::dds::DataWriter* writer_;
  std::unique_ptr<internal::WriterListener> listener_;
  const bool paced_;
  Millis wait_before_holding_{2000};
  Mutex held_mutex_;
  std::map<Handle, Held> held_ GUARDED_BY(held_mutex_);
};

// A typed DataReader on T's topic. Made by Participant::CreateReader; not copyable.
template <typename T>
class Reader {
 public:
  Reader(Participant* owner, eprosima::fastdds::dds::DataReader* reader,
         std::unique_ptr<internal::ReaderListener> listener)
      : owner_(owner), reader_(reader), listener_(std::move(listener)) {}
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Removes and returns up to `max_samples` received samples, oldest first. Notifications
  // without data (valid_data false) are included so that callers see instances go away.
  std::vector<Received<T>> Take(size_t max_samples = 4096) {
    std::vector<Received<T>> out;
    eprosima::fastdds::dds::SampleInfo info;
    while (out.size() < max_samples) {
      Received<T> item;
      if (reader_->take_next_sample(&item.data, &info) != ReturnCodeOk()) break;
      item.meta = MetaFrom(info);
      out.push_back(std::move(item));
    }
    return out;
  }
  // True when unread data is waiting; false at the timeout.
  bool WaitForData(Millis timeout) {
    return reader_->wait_for_unread_message(
        eprosima::fastrtps::Duration_t(static_cast<double>(timeout.count()) / 1000.0));
  }
  // `callback` runs on a DDS thread each time data arrives; keep it cheap (wake a loop).
  void SetDataCallback(std::function<void()> callback) {
    listener_->SetDataCallback(std::move(callback));
  }
  // True once at least `writers` writers are matched, false at the timeout.
  bool WaitForMatched(int writers, Millis timeout) {
    return listener_->matched.WaitFor(writers, timeout);
  }
  int matched_writers() const { return listener_->matched.count(); }
  // Matched writers whose liveliness lease holds (topics with a lease: AgentState).
  int alive_writers() const { return listener_->alive_writers.load(); }
  // Writers whose liveliness lease expired (their process died) since the last call, as
  // SampleMeta::writer_guid strings.
  std::vector<std::string> TakeLostWriters() { return listener_->TakeLostWriters(); }

 private:
  static eprosima::fastrtps::types::ReturnCode_t ReturnCodeOk() {
    return eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  Participant* owner_;
  eprosima::fastdds::dds::DataReader* reader_;
  std::unique_ptr<internal::ReaderListener> listener_;
};

// One process's membership of a DDS domain, and the factory of its Writers and Readers.
class Participant {
 public:
  // Joins options.domain_id with the transports of `options`; Unavailable when Fast DDS cannot.
  static StatusOr<std::unique_ptr<Participant>> Create(const DdsOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // A writer on T's topic with its profile's writer QoS (qos.h). The topic is created on first
  // use and shared by every writer and reader of this participant.
  template <typename T>
  StatusOr<std::unique_ptr<Writer<T>>> CreateWriter() {
    using Traits = TopicTraits<T>;
    StatusOr<eprosima::fastdds::dds::Topic*> topic =
        TopicFor(Traits::kId, [] { return new typename Traits::PubSubType(); });
    if (!topic.ok()) return topic.status();
    auto listener = std::make_unique<internal::WriterListener>();
    eprosima::fastdds::dds::DataWriter* writer =
        publisher_->create_datawriter(*topic, WriterQosFor(Traits::kId), listener.get());
    if (writer == nullptr) {
      return Status::Internal(std::string("could not create a DataWriter on ") +
                              InfoFor(Traits::kId).name + " (QoS or resource limits)");
    }
    return std::make_unique<Writer<T>>(this, writer, std::move(listener));
  }

  // A reader on T's topic. `role` picks among the profile's reader QoS (qos.h): kLatest gets
  // the newest sample of each instance, kArchive (the recorder) every sample a writer holds.
  template <typename T>
  StatusOr<std::unique_ptr<Reader<T>>> CreateReader(ReaderRole role = ReaderRole::kLatest) {
    using Traits = TopicTraits<T>;
    StatusOr<eprosima::fastdds::dds::Topic*> topic =
        TopicFor(Traits::kId, [] { return new typename Traits::PubSubType(); });
    if (!topic.ok()) return topic.status();
    auto listener = std::make_unique<internal::ReaderListener>();
    eprosima::fastdds::dds::DataReader* reader =
        subscriber_->create_datareader(*topic, ReaderQosFor(Traits::kId, role), listener.get());
    if (reader == nullptr) {
      return Status::Internal(std::string("could not create a DataReader on ") +
                              InfoFor(Traits::kId).name + " (QoS or resource limits)");
    }
    return std::make_unique<Reader<T>>(this, reader, std::move(listener));
  }

  const DdsOptions& options() const { return options_; }
  // The QoS the participant runs with, after profiles and options (for diagnostics and tests).
  eprosima::fastdds::dds::DomainParticipantQos qos() const;
  std::string guid_prefix() const;

  // Used by Writer and Reader destructors.
  void DeleteWriter(eprosima::fastdds::dds::DataWriter* writer);
  void DeleteReader(eprosima::fastdds::dds::DataReader* reader);

 private:
  explicit Participant(const DdsOptions& options) : options_(options) {}
  StatusOr<eprosima::fastdds::dds::Topic*> TopicFor(
      TopicId id, const std::function<eprosima::fastdds::dds::TopicDataType*()>& make_type);

  DdsOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  Mutex topics_mutex_;
  std::map<TopicId, eprosima::fastdds::dds::Topic*> topics_ GUARDED_BY(topics_mutex_);
};

template <typename T>
Writer<T>::~Writer() {
  owner_->DeleteWriter(writer_);
}

template <typename T>
Reader<T>::~Reader() {
  owner_->DeleteReader(reader_);
}

}  // namespace bionic::dds
