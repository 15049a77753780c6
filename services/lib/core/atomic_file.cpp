#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>

namespace bionic {
namespace {

// A temporary name no other writer of `path` uses at the same time: threads of one process
// (the study's shards in one test) share the pid, and the hosts of a shared filesystem (a
// study's array tasks) can share a pid.
std::string TemporaryFor(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  char host[64] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return path + ".tmp." + host + "." + std::to_string(getpid()) + "." +
         std::to_string(counter.fetch_add(1));
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = TemporaryFor(path);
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
