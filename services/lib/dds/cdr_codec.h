// A message as the bytes DDS would put on the wire (CDR, via the fastddsgen type support):
// how the recorder keeps each sample exactly, to republish it later unchanged, and how the
// gateway's store keeps sessions, readings and maps across a restart. T is one of the six topic
// types of topics.h.
//
//   const std::vector<uint8_t> cdr = dds::ToCdr(reading);        // into a BLOB column
//   stmt->BindBlob(1, cdr.data(), cdr.size());
//   ...
//   StatusOr<msg::Measurement> back = dds::FromCdr<msg::Measurement>(stmt->Bytes(0));
//   if (!back.ok()) return back.status();                        // kDataLoss
//
// The bytes start with the 4-byte CDR encapsulation header, which records their byte order, so
// a store read on another host decodes the same. For the same messages as JSON, for people and
// SQL queries, see json_codec.h.
#pragma once

#include <cstdint>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "core/status.h"
#include "dds/topics.h"

namespace bionic::dds {

// The serialized message, header included. The buffer is sized by the type support, so it
// does not fail in practice; if serializing ever did, the result is empty (and FromCdr refuses
// it).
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
// written by an earlier version stays readable. kDataLoss when `bytes` is empty or does not
// decode as T even with the padding.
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
