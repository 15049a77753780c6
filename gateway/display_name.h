// A person's display name as a session keeps and compares it (Unicode UAX #15 and UTS #39,
// through ICU): two people must not look alike on the map or in the export.
#pragma once

#include <string>

#include "core/status.h"

namespace bionic::gateway {

// The name as stored: NFC ("Zoë" typed as e + combining diaeresis is the same "Zoë"), trimmed of
// white space at both ends. Refused: names CheckText refuses, names of white space only, and
// names that mix scripts whose letters look alike (a Cyrillic "А" in "Аna"; Latin with Han,
// Kana or Hangul is fine).
StatusOr<std::string> NormalizeDisplayName(const std::string& raw, const std::string& field,
                                           size_t max_characters);

// The form in which two stored names are one: case-folded, then reduced to their confusable
// skeletons, so "ana", "ANA" and a name that only looks like "Ana" compare equal.
std::string NameKey(const std::string& normalized);

}  // namespace bionic::gateway
