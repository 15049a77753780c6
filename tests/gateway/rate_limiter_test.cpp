// Token buckets on explicit clocks: per agent (two agents never share one) and per address.
#include "gateway/rate_limiter.h"

#include <gtest/gtest.h>

namespace bionic::gateway {
namespace {

constexpr int64_t kT0 = 1'765'760'000'000;

int Allowed(RateLimiter& limiter, const std::string& key, int64_t now_ms, int tries = 100) {
  int n = 0;
  for (int i = 0; i < tries; ++i) n += limiter.Take(key, now_ms);
  return n;
}

// A single limiter shared by every agent would let Ben through only what Ana left over.
TEST(RegistryRateLimiter, OneAgentAtItsLimitDoesNotLimitAnother) {
  RateLimiter limiter({/*rate_per_s=*/10.0, /*burst=*/20.0});
  EXPECT_EQ(Allowed(limiter, "s-1/a1", kT0), 20);
  EXPECT_FALSE(limiter.Take("s-1/a1", kT0));
  EXPECT_EQ(Allowed(limiter, "s-1/a2", kT0), 20);
  // The same agent id in another session is another agent.
  EXPECT_EQ(Allowed(limiter, "s-2/a1", kT0), 20);
  EXPECT_EQ(limiter.keys(), 3u);
  // Half a second later each has five more, whatever the others did.
  EXPECT_EQ(Allowed(limiter, "s-1/a1", kT0 + 500), 5);
  EXPECT_EQ(Allowed(limiter, "s-1/a2", kT0 + 500), 5);
}

TEST(RegistryRateLimiter, ABucketRefillsAtItsRateUpToItsBurst) {
  const RateOptions options{2.0, 5.0};
  TokenBucket bucket(options, kT0);
  int n = 0;
  while (bucket.Take(options, kT0)) ++n;
  EXPECT_EQ(n, 5);
  EXPECT_DOUBLE_EQ(bucket.Available(options, kT0 + 1000), 2.0);
  EXPECT_DOUBLE_EQ(bucket.Available(options, kT0 + 3'600'000), 5.0);  // no more than the burst
  // A clock stepping back gives nothing and takes nothing.
  EXPECT_DOUBLE_EQ(bucket.Available(options, kT0 - 10'000), 0.0);
  EXPECT_TRUE(bucket.Take(options, kT0 + 500));
  EXPECT_FALSE(bucket.Take(options, kT0 + 500));
  RateLimiter limiter(options);
  EXPECT_TRUE(limiter.Take("k", kT0));
  limiter.Forget("k");
  EXPECT_EQ(limiter.keys(), 0u);
}

TEST(RegistryRateLimiter, AddressesHaveTheirOwnBucketsInABoundedTable) {
  AddressRateLimiter limiter({1.0, 2.0});
  EXPECT_TRUE(limiter.Take("10.0.0.1", kT0));
  EXPECT_TRUE(limiter.Take("10.0.0.1", kT0));
  EXPECT_FALSE(limiter.Take("10.0.0.1", kT0));
  EXPECT_TRUE(limiter.Empty("10.0.0.1", kT0));
  EXPECT_FALSE(limiter.Empty("10.0.0.2", kT0));  // never seen: not empty, and not taken from
  EXPECT_TRUE(limiter.Take("10.0.0.2", kT0));
  EXPECT_FALSE(limiter.Empty("10.0.0.1", kT0 + 1000));
  // A full table refuses a new address until buckets have refilled, which are then forgotten.
  for (size_t i = 2; i < AddressRateLimiter::kMaxAddresses; ++i) {
    ASSERT_TRUE(
        limiter.Take("10.1." + std::to_string(i / 256) + "." + std::to_string(i % 256), kT0));
  }
  EXPECT_FALSE(limiter.Take("10.9.9.9", kT0));
  EXPECT_TRUE(limiter.Take("10.9.9.9", kT0 + 2000));
}

}  // namespace
}  // namespace bionic::gateway
