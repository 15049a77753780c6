#include "gateway/tokens.h"

#include <openssl/crypto.h>
#include <openssl/rand.h>
#include <openssl/sha.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/log.h"
#include "gateway/secrets.h"

namespace bionic::gateway {
namespace {

std::string Hex(const unsigned char* data, size_t size) {
  std::string out;
  char hex[3];
  for (size_t i = 0; i < size; ++i) {
    std::snprintf(hex, sizeof hex, "%02x", data[i]);
    out += hex;
  }
  return out;
}

constexpr char kHashPrefix[] = "sha256:";
constexpr char kRevokedPrefix[] = "revoked:";
constexpr char kDerivedPrefix[] = "hmac:";

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

std::string RandomToken(size_t bytes) {
  std::vector<unsigned char> raw(bytes);
  if (RAND_bytes(raw.data(), static_cast<int>(raw.size())) != 1) {
    BIONIC_LOG(Error) << "OpenSSL RAND_bytes failed: no random source for tokens; stopping";
    std::abort();
  }
  return Hex(raw.data(), raw.size());
}

std::string TokenHash(const std::string& token) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(token.data()), token.size(), digest);
  return Hex(digest, sizeof digest);
}

bool ConstantTimeEquals(const std::string& a, const std::string& b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string JoinTokens::NewStored() { return kDerivedPrefix + RandomToken(16); }

std::string JoinTokens::Derive(const std::string& join_key, const std::string& session_id,
                               const std::string& stored) {
  if (!StartsWith(stored, kDerivedPrefix)) return stored;
  return DeriveToken(join_key,
                     "join/" + session_id + "/" + stored.substr(sizeof kDerivedPrefix - 1));
}

StoredAgentToken StoredAgentToken::Parse(const std::string& stored) {
  StoredAgentToken t;
  if (StartsWith(stored, kRevokedPrefix)) {
    t.kind = Kind::kRevoked;
  } else if (StartsWith(stored, kHashPrefix)) {
    t.kind = Kind::kHashed;
    t.hash = stored.substr(sizeof kHashPrefix - 1);
  } else {
    t.kind = Kind::kLegacy;
    t.hash = TokenHash(stored);
  }
  return t;
}

std::string StoredAgentToken::OfHash(const std::string& hash) { return kHashPrefix + hash; }

std::string StoredAgentToken::Revoked(const std::string& session_id, const std::string& agent_id) {
  return std::string(kRevokedPrefix) + session_id + ":" + agent_id;
}

}  // namespace bionic::gateway
