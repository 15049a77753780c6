#include "dds/listeners.h"

#include "dds/participant.h"

namespace bionic::dds::internal {

namespace f = eprosima::fastdds::dds;

void MatchCounter::Set(int count) {
  {
    MutexLock lock(&mutex_);
    count_.store(count);
  }
  changed_.SignalAll();
}

bool MatchCounter::WaitFor(int count, std::chrono::milliseconds timeout) {
  MutexLock lock(&mutex_);
  return changed_.WaitFor(lock, timeout, [&] { return count_.load() >= count; });
}

void WriterListener::on_publication_matched(f::DataWriter*, const f::PublicationMatchedStatus& s) {
  matched.Set(s.current_count);
}

void ReaderListener::on_subscription_matched(f::DataReader*,
                                             const f::SubscriptionMatchedStatus& s) {
  matched.Set(s.current_count);
}

void ReaderListener::on_data_available(f::DataReader*) {
  std::function<void()> callback;
  {
    MutexLock lock(&mutex_);
    callback = on_data_;
  }
  if (callback) callback();
}

void ReaderListener::on_liveliness_changed(f::DataReader*, const f::LivelinessChangedStatus& s) {
  alive_writers.store(s.alive_count);
  // A writer that lost liveliness, or was removed while alive (its participant's lease ran
  // out): either way the process behind it is gone.
  if (s.not_alive_count_change > 0 || s.alive_count_change < 0) {
    MutexLock lock(&mutex_);
    lost_writers_.push_back(
        GuidToString(eprosima::fastrtps::rtps::iHandle2GUID(s.last_publication_handle)));
  }
  // A writer that lost liveliness produces NOT_ALIVE samples only once its instances are
  // updated; waking the owner lets it look at its instances now.
  on_data_available(nullptr);
}

std::vector<std::string> ReaderListener::TakeLostWriters() {
  MutexLock lock(&mutex_);
  std::vector<std::string> out;
  out.swap(lost_writers_);
  return out;
}

void ReaderListener::SetDataCallback(std::function<void()> callback) {
  MutexLock lock(&mutex_);
  on_data_ = std::move(callback);
}

}  // namespace bionic::dds::internal
