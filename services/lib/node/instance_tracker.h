// Who each DDS instance and writer speaks for, kept by a service node so that a notification
// without data (an instance disposed, its writer gone) can be named, and the session a
// disposed SessionConfig took away. Free of the middleware: it reads only SampleMeta.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "node/sample_meta.h"

namespace bionic::node {

// Who each DDS instance and writer speaks for, so that a notification without data (an
// instance disposed or its writer gone) and a writer whose liveliness lapsed can be named.
template <typename Key>
class InstanceTracker {
 public:
  void Seen(const SampleMeta& meta, const Key& key) {
    key_of_instance_[meta.instance] = key;
    keys_of_writer_[meta.writer_guid].insert(key);
  }
  // The key of a notification's instance, if it was seen.
  std::optional<Key> Of(const SampleMeta& meta) const {
    auto found = key_of_instance_.find(meta.instance);
    if (found == key_of_instance_.end()) return std::nullopt;
    return found->second;
  }
  // The instance is gone for good (disposed): its key is no longer needed.
  void Forget(const SampleMeta& meta) { key_of_instance_.erase(meta.instance); }
  // Every key `writer_guid` spoke for; it is forgotten.
  std::set<Key> TakeWriter(const std::string& writer_guid) {
    auto found = keys_of_writer_.find(writer_guid);
    if (found == keys_of_writer_.end()) return {};
    std::set<Key> keys = std::move(found->second);
    keys_of_writer_.erase(found);
    return keys;
  }

 private:
  std::map<std::array<uint8_t, 16>, Key> key_of_instance_;
  std::map<std::string, std::set<Key>> keys_of_writer_;
};

// The session a SessionConfig notification without data took off DDS: its publisher archived
// or deleted it (a writer that merely went away does not dispose). Services then let go of
// what they hold of it and unregister what they published for it, so a season of sessions
// does not fill their writers' histories. `seen` holds the sessions' instances.
inline std::optional<std::string> SessionDisposed(InstanceTracker<std::string>& seen,
                                                  const SampleMeta& meta) {
  if (meta.valid_data || !meta.disposed) return std::nullopt;
  std::optional<std::string> id = seen.Of(meta);
  seen.Forget(meta);
  return id;
}

}  // namespace bionic::node
