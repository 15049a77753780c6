// A sample as a service node receives it: the data and what the middleware says about it (a
// notification without data, which writer sent it, which instance it is). The DDS layer fills
// these in (dds/participant.h); the services' logic takes them without depending on Fast DDS.
//
//   for (Received<msg::SessionConfig>& s : reader->Take()) {
//     if (s.meta.valid_data) {
//       seen.Seen(s.meta, s.data.session_id());           // node/instance_tracker.h
//       service.OnConfig(s.data, NowUnixMs());
//     } else if (auto gone = SessionDisposed(seen, s.meta)) {
//       service.OnSessionGone(*gone);                       // named by its instance
//     }
//   }
//
// A notification without data carries no key either: only meta.instance says which instance it
// is about, which is why nodes keep an InstanceTracker.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace bionic::node {

// What the middleware says about one sample.
struct SampleMeta {
  // False for a notification that carries no data: the instance was disposed, or its last
  // writer went away (instance_alive is false then). `data` is then not to be read.
  bool valid_data = true;
  // False once the instance is disposed or no live writer is left for it.
  bool instance_alive = true;
  // A writer disposed the instance (it ended it on purpose: a session archived or deleted), as
  // opposed to its writers going away.
  bool disposed = false;
  int64_t source_unix_ns = 0;     // writer's clock when written, ns since the Unix epoch
  int64_t reception_unix_ns = 0;  // our clock when received, ns since the Unix epoch
  std::string writer_guid;        // identity of the DataWriter, "prefix.entity" in hex
  // The instance handle (key hash): equal for every sample of one key, from any writer.
  std::array<uint8_t, 16> instance{};
};

// One sample of type T (an IDL message) and its metadata, as Reader<T>::Take returns them.
template <typename T>
struct Received {
  T data;
  SampleMeta meta;
};

}  // namespace bionic::node
