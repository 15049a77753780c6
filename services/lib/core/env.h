// Reading configuration from the environment, with the variable named in every error.
#pragma once

#include <string>

#include "core/status.h"

namespace bionic {

// The variable's value, or `fallback` when it is unset or empty.
std::string GetEnvString(const char* name, const std::string& fallback);
// Parses an integer in [min_value, max_value]; unset or empty yields `fallback`.
StatusOr<int> GetEnvInt(const char* name, int fallback, int min_value, int max_value);
// "1", "true", "yes", "on" are true; "0", "false", "no", "off" false; others are an error.
StatusOr<bool> GetEnvBool(const char* name, bool fallback);

}  // namespace bionic
