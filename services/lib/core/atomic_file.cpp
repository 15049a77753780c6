#include "core/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>

namespace bionic {

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return Status::Unavailable("cannot write " + temporary);
    out << content;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      return Status::Unavailable("writing " + temporary + " failed");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    return Status::Unavailable("cannot rename " + temporary + " to " + path);
  }
  return Status::Ok();
}

}  // namespace bionic
