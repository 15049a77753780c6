#include "gateway/secrets.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "core/log.h"
#include "gateway/registry.h"

namespace bionic::gateway {
namespace {

bool IsHex(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

}  // namespace

StatusOr<std::string> LoadOrCreateSecret(const std::string& path, size_t bytes) {
  // O_EXCL: of two gateways starting on one folder, one writes and the other reads its key.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd >= 0) {
    const std::string secret = RandomToken(bytes) + "\n";
    const bool written =
        ::write(fd, secret.data(), secret.size()) == static_cast<ssize_t>(secret.size()) &&
        ::fsync(fd) == 0;
    ::close(fd);
    if (!written) {
      ::unlink(path.c_str());
      return Status::Unavailable("cannot write " + path + ": " + std::strerror(errno));
    }
  } else if (errno != EEXIST) {
    return Status::Unavailable("cannot create " + path + ": " + std::strerror(errno));
  }
  // Tightened if someone loosened it: the key is as good as the file's mode.
  if (::chmod(path.c_str(), 0600) != 0) {
    return Status::Unavailable("cannot make " + path + " owner-only: " + std::strerror(errno));
  }
  std::ifstream in(path);
  std::string secret;
  std::getline(in, secret);
  if (!in && !in.eof()) return Status::Unavailable("cannot read " + path);
  if (secret.size() < 32 || !IsHex(secret)) {
    return Status::FailedPrecondition(path + " holds no key (at least 32 hex digits); remove it " +
                                      "and a new one is made at the next start");
  }
  return secret;
}

std::string DeriveToken(const std::string& key, const std::string& message) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
           reinterpret_cast<const unsigned char*>(message.data()), message.size(), digest,
           &size) == nullptr ||
      size < 16) {
    // As with RAND_bytes: a gateway that cannot compute its tokens must not hand out any.
    BIONIC_LOG(Error) << "OpenSSL HMAC-SHA256 failed; stopping";
    std::abort();
  }
  std::string out;
  char hex[3];
  for (unsigned int i = 0; i < 16; ++i) {
    std::snprintf(hex, sizeof hex, "%02x", digest[i]);
    out += hex;
  }
  return out;
}

}  // namespace bionic::gateway
