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

// Zero bytes appended to a stored message that ends too early: enough for the fields a type
// has gained at its end since the message was stored (strings, numbers, booleans), each of
// which then decodes as empty, 0 or false.
inline constexpr uint32_t kCdrTrailingFieldsPadding = 64;

// The message `bytes` hold. A message stored before its type gained trailing fields (the IDL
// grows only at the end of a struct) decodes with those fields at their zero values, so a store
// written by an earlier version stays readable.
template <typename T>
StatusOr<T> FromCdr(const std::vector<uint8_t>& bytes) {
  typename TopicTraits<T>::PubSubType type;
  const auto decode = [&](uint32_t padding, T* message) {
    const uint32_t length = static_cast<uint32_t>(bytes.size()) + padding;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(length);
    std::copy(bytes.begin(), bytes.end(), payload.data);
    std::fill(payload.data + bytes.size(), payload.data + length, 0);
    payload.length = length;
    return type.deserialize(&payload, message);
  };
  T message;
  if (bytes.empty()) return Status::DataLoss("a stored message could not be decoded");
  if (decode(0, &message)) return message;
  message = T();
  if (decode(kCdrTrailingFieldsPadding, &message)) return message;
  return Status::DataLoss("a stored message could not be decoded");
}

}  // namespace bionic::dds
