// Secrets the gateway keeps outside its database, each in an owner-only file of its data folder:
// the laptop key (what the loopback listener asks the laptop's own dashboard and tools for) and
// the join key (from which every session's join token is derived, so the database holds none).
#pragma once

#include <string>

#include "core/status.h"

namespace bionic::gateway {

// The secret in `path` (hex, one line), or a new one of `bytes` random bytes written there
// with mode 0600 when the file does not exist. A file that exists but holds no such secret, or
// that cannot be written, is an error naming it: a gateway must not run on a guessable key.
StatusOr<std::string> LoadOrCreateSecret(const std::string& path, size_t bytes = 32);

// HMAC-SHA256 of `message` under `key`, as 32 hex characters (128 bits): a token that only the
// holder of the key can recompute.
std::string DeriveToken(const std::string& key, const std::string& message);

}  // namespace bionic::gateway
