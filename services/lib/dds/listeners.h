// The Fast DDS listeners behind dds::Writer and dds::Reader: matched peers, data arriving,
// writers losing liveliness. The participant's templates need them complete; nothing outside
// the DDS layer uses them (the public face is Writer::WaitForMatched, Reader::SetDataCallback,
// Reader::alive_writers and Reader::TakeLostWriters in participant.h).
//
// Fast DDS calls the on_* methods on its own threads while the owner reads the results on its
// thread, so every member here is atomic or behind a mutex.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include "core/mutex.h"

namespace bionic::dds::internal {

// Counts matched peers and wakes waiters; shared by the writer and reader listeners.
class MatchCounter {
 public:
  // Records the current number of matched peers and wakes every waiter.
  void Set(int count);
  int count() const { return count_.load(); }
  // True once at least `count` peers are matched, false at the timeout.
  bool WaitFor(int count, std::chrono::milliseconds timeout);

 private:
  // Atomic for count(); written with mutex_ held so that a waiter cannot miss a change.
  std::atomic<int> count_{0};
  Mutex mutex_;
  CondVar changed_;
};

// A writer's listener: counts the readers matched to it.
class WriterListener : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
  MatchCounter matched;
};

// A reader's listener: counts matched writers, runs the owner's data callback, and keeps the
// writers whose liveliness was lost.
class ReaderListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
  // Runs the data callback, if one is set, on the DDS thread.
  void on_data_available(eprosima::fastdds::dds::DataReader*) override;
  // Updates alive_writers, remembers a writer that lost liveliness or was removed while alive,
  // and runs the data callback so that the owner looks at its instances at once.
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;
  // Replaces the data callback (an empty one: none). The callback runs on a DDS thread with no
  // lock held, so it should only wake a loop; a copy taken just before a replacement may still
  // run once after it.
  void SetDataCallback(std::function<void()> callback);
  // Writers (GUID strings, as SampleMeta::writer_guid spells them) whose liveliness was lost, or
  // which were removed while alive, since the last call; a writer may appear more than once.
  std::vector<std::string> TakeLostWriters();

  MatchCounter matched;
  std::atomic<int> alive_writers{0};  // matched writers alive, as Fast DDS last reported

 private:
  Mutex mutex_;
  std::function<void()> on_data_ GUARDED_BY(mutex_);
  std::vector<std::string> lost_writers_ GUARDED_BY(mutex_);
};

}  // namespace bionic::dds::internal
