// The Fast DDS listeners behind dds::Writer and dds::Reader: matched peers, data arriving,
// writers losing liveliness. The participant's templates need them complete; nothing outside
// the DDS layer uses them.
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

class WriterListener : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
  MatchCounter matched;
};

class ReaderListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
  void on_data_available(eprosima::fastdds::dds::DataReader*) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;
  void SetDataCallback(std::function<void()> callback);
  // Writers (GUID strings) whose liveliness was lost since the last call.
  std::vector<std::string> TakeLostWriters();

  MatchCounter matched;
  std::atomic<int> alive_writers{0};

 private:
  Mutex mutex_;
  std::function<void()> on_data_ GUARDED_BY(mutex_);
  std::vector<std::string> lost_writers_ GUARDED_BY(mutex_);
};

}  // namespace bionic::dds::internal
