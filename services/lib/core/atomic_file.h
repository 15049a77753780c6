// Writing a file so that readers see either the old content or the whole new content, never
// a partial file: write to a temporary beside it, then rename.
#pragma once

#include <string>

#include "core/status.h"

namespace bionic {

Status WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace bionic
