// Parsing of the small value formats shared by several commands, and the one place where a
// command's failed Status becomes a one-line message and an exit code.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::cli {

// "100x80" → 100, 80 (each in [1, 100000]).
Status ParseGridSize(const std::string& text, int* width, int* height);
// "12.5,-3" → 12.5, -3; `flag` names the option in the message.
Status ParsePair(const std::string& text, const std::string& flag, double* a, double* b);
// "1,2,4" → {1, 2, 4}.
StatusOr<std::vector<int>> ParseIntList(const std::string& text, const std::string& flag);
// "a,b" → {"a", "b"}; empty items are an error.
StatusOr<std::vector<std::string>> ParseNameList(const std::string& text, const std::string& flag);

// Prints "bionic COMMAND: error: MESSAGE" for a failure; returns the exit code (0 or 1).
int ReportStatus(const std::string& command, const Status& status);

}  // namespace bionic::cli
