#include "cli/parse.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace bionic::cli {
namespace {

bool ParseDouble(const std::string& text, double* out) {
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && errno == 0 && std::isfinite(*out);
}

bool ParseInt(const std::string& text, long min_value, long max_value, long* out) {
  char* end = nullptr;
  errno = 0;
  *out = std::strtol(text.c_str(), &end, 10);
  return !text.empty() && *end == '\0' && errno == 0 && *out >= min_value && *out <= max_value;
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

}  // namespace

Status ParseGridSize(const std::string& text, int* width, int* height) {
  const size_t x = text.find('x');
  long w = 0, h = 0;
  if (x == std::string::npos || !ParseInt(text.substr(0, x), 1, 100000, &w) ||
      !ParseInt(text.substr(x + 1), 1, 100000, &h)) {
    return Status::InvalidArgument("--grid '" + text +
                                   "' must be WxH with whole numbers of cells ≥ 1, e.g. 100x100");
  }
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return Status::Ok();
}

Status ParsePair(const std::string& text, const std::string& flag, double* a, double* b) {
  const std::vector<std::string> parts = Split(text, ',');
  if (parts.size() != 2 || !ParseDouble(parts[0], a) || !ParseDouble(parts[1], b)) {
    return Status::InvalidArgument(flag + " '" + text + "' must be two numbers, A,B");
  }
  return Status::Ok();
}

StatusOr<std::vector<int>> ParseIntList(const std::string& text, const std::string& flag) {
  std::vector<int> values;
  for (const std::string& part : Split(text, ',')) {
    long v = 0;
    if (!ParseInt(part, 1, 1000000, &v)) {
      return Status::InvalidArgument(flag + " '" + text +
                                     "' must be a comma-separated list of positive integers");
    }
    values.push_back(static_cast<int>(v));
  }
  if (values.empty()) return Status::InvalidArgument(flag + " must not be empty");
  return values;
}

StatusOr<std::vector<std::string>> ParseNameList(const std::string& text, const std::string& flag) {
  std::vector<std::string> names = Split(text, ',');
  for (const std::string& n : names) {
    if (n.empty()) return Status::InvalidArgument(flag + " '" + text + "' has an empty item");
  }
  if (names.empty()) return Status::InvalidArgument(flag + " must not be empty");
  return names;
}

int ReportStatus(const std::string& command, const Status& status) {
  if (status.ok()) return 0;
  std::cerr << "bionic " << command << ": error: " << status.message() << "\n";
  return 1;
}

}  // namespace bionic::cli
