// What the protobuf JSON parser lets through and the API must not: a key given twice (which
// copy wins is parser-dependent, so two readers of one body can disagree), and required fields
// that are missing or null (proto3 would quietly make them 0 — a valid, very wrong reading).
#pragma once

#include <set>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::gateway {

struct JsonShape {
  // Dotted paths of every key that has a non-null value: "value", "fix.latDeg".
  std::set<std::string> present;
};

// Walks `body` (at most `max_depth` nested objects/arrays): InvalidArgument for malformed JSON
// or a key repeated within one object.
StatusOr<JsonShape> ScanJson(const std::string& body, int max_depth = 16);

// InvalidArgument naming the first of `required` (dotted paths) that `shape` lacks.
Status RequireFields(const JsonShape& shape, const std::vector<std::string>& required);

}  // namespace bionic::gateway
