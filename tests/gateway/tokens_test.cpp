// Tokens: hashes, derived join tokens and the stored forms of agent tokens.
#include "gateway/tokens.h"

#include <gtest/gtest.h>

#include "gateway/secrets.h"

namespace bionic::gateway {
namespace {

const std::string kKey = "0123456789abcdef0123456789abcdef";

TEST(RegistryTokens, AJoinTokenIsDerivedFromTheKeySessionAndNonceAlone) {
  const std::string stored = JoinTokens::NewStored();
  ASSERT_EQ(stored.rfind("hmac:", 0), 0u);
  EXPECT_EQ(stored.size(), 5u + 32u);  // 16 random bytes as hex
  const std::string token = JoinTokens::Derive(kKey, "s-1", stored);
  EXPECT_EQ(token.size(), 32u);
  EXPECT_EQ(token, JoinTokens::Derive(kKey, "s-1", stored));  // after a restart, the same
  EXPECT_EQ(token, DeriveToken(kKey, "join/s-1/" + stored.substr(5)));
  EXPECT_NE(token, JoinTokens::Derive(kKey, "s-2", stored));
  EXPECT_NE(token, JoinTokens::Derive("another key", "s-1", stored));
  EXPECT_NE(token, JoinTokens::Derive(kKey, "s-1", JoinTokens::NewStored()));
  EXPECT_EQ(token.find(stored.substr(5)), std::string::npos);  // the nonce is not the token
  // A token stored before tokens were derived is still good.
  EXPECT_EQ(JoinTokens::Derive(kKey, "s-1", "0ld70k3n"), "0ld70k3n");
}

TEST(RegistryTokens, AnAgentTokenIsStoredAsItsHashOrAsRevoked) {
  const std::string token = RandomToken(32);
  const std::string hash = TokenHash(token);
  const std::string stored = StoredAgentToken::OfHash(hash);
  EXPECT_EQ(stored.find(token), std::string::npos);
  StoredAgentToken parsed = StoredAgentToken::Parse(stored);
  EXPECT_EQ(parsed.kind, StoredAgentToken::Kind::kHashed);
  EXPECT_EQ(parsed.hash, hash);
  parsed = StoredAgentToken::Parse(StoredAgentToken::Revoked("s-1", "a2"));
  EXPECT_EQ(parsed.kind, StoredAgentToken::Kind::kRevoked);
  EXPECT_TRUE(parsed.hash.empty());
  EXPECT_NE(StoredAgentToken::Revoked("s-1", "a2"), StoredAgentToken::Revoked("s-1", "a3"));
  parsed = StoredAgentToken::Parse(token);  // from before tokens were hashed
  EXPECT_EQ(parsed.kind, StoredAgentToken::Kind::kLegacy);
  EXPECT_EQ(parsed.hash, hash);
}

TEST(RegistryTokens, HashesRandomTokensAndComparisons) {
  // FIPS 180-2's test vector.
  EXPECT_EQ(TokenHash("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string a = RandomToken(16), b = RandomToken(16);
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
  EXPECT_TRUE(ConstantTimeEquals(a, a));
  EXPECT_FALSE(ConstantTimeEquals(a, b));
  EXPECT_FALSE(ConstantTimeEquals(a, a.substr(1)));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
}

}  // namespace
}  // namespace bionic::gateway
