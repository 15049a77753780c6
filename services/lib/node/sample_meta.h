// A sample as a service node receives it: the data and what the middleware says about it (a
// notification without data, which writer sent it, which instance it is). The DDS layer fills
// these in (dds/participant.h); the services' logic takes them without depending on Fast DDS.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace bionic::node {

struct SampleMeta {
  // False for a notification that carries no data: the instance was disposed, or its last
  // writer went away (instance_alive is false then).
  bool valid_data = true;
  bool instance_alive = true;
  bool disposed = false;
  int64_t source_unix_ns = 0;          // writer's clock when written
  int64_t reception_unix_ns = 0;       // our clock when received
  std::string writer_guid;             // identity of the DataWriter, "prefix.entity" in hex
  std::array<uint8_t, 16> instance{};  // the instance handle (key hash)
};

template <typename T>
struct Received {
  T data;
  SampleMeta meta;
};

}  // namespace bionic::node
