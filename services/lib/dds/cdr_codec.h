// A message as the bytes DDS would put on the wire (CDR, via the fastddsgen type support):
// how the recorder keeps each sample exactly, to republish it later unchanged.
#pragma once

#include <cstdint>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "core/status.h"
#include "dds/topics.h"

namespace bionic::dds {

template <typename T>
std::vector<uint8_t> ToCdr(const T& message) {
  typename TopicTraits<T>::PubSubType type;
  T copy = message;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  type.serialize(&copy, &payload);
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

template <typename T>
StatusOr<T> FromCdr(const std::vector<uint8_t>& bytes) {
  typename TopicTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<uint32_t>(bytes.size());
  T message;
  if (bytes.empty() || !type.deserialize(&payload, &message)) {
    return Status::DataLoss("a stored message could not be decoded");
  }
  return message;
}

}  // namespace bionic::dds
