// The gateway's credentials, made and checked in one place: random tokens, the hashes the store
// keeps of agent tokens, and join tokens derived from the join key (secrets.h), so that the
// store holds no credential a copy of it could be used with.
#pragma once

#include <cstddef>
#include <string>

namespace bionic::gateway {

// A random token of `bytes` bytes, as hex. A gateway that cannot draw random bytes must not
// hand out credentials: it aborts (OpenSSL's RAND_bytes failing means no entropy source).
std::string RandomToken(size_t bytes);
// SHA-256 of a token, hex: what the store keeps and what requests are compared against.
std::string TokenHash(const std::string& token);
// Equal, in time independent of where they differ (for secrets of equal length).
bool ConstantTimeEquals(const std::string& a, const std::string& b);

// A session's join token as the store keeps it: "hmac:<nonce>", from which the token is derived
// with the join key; a bare value is a token from before, kept until the join token is replaced.
struct JoinTokens {
  // A new stored form (a fresh nonce).
  static std::string NewStored();
  // The join token of session `session_id` from its stored form.
  static std::string Derive(const std::string& join_key, const std::string& session_id,
                            const std::string& stored);
};

// An agent's token as the agents table keeps it: "sha256:<hex>" for a token,
// "revoked:<session>:<agent>" for none (the column is unique); a bare token is from before
// tokens were hashed and is hashed on load.
struct StoredAgentToken {
  enum class Kind { kHashed, kRevoked, kLegacy };
  Kind kind = Kind::kHashed;
  std::string hash;  // kHashed and kLegacy: the token's hash; empty when revoked

  static StoredAgentToken Parse(const std::string& stored);
  static std::string OfHash(const std::string& hash);
  static std::string Revoked(const std::string& session_id, const std::string& agent_id);
};

}  // namespace bionic::gateway
