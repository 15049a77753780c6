// Token buckets: `rate_per_s` tokens a second, at most `burst` held, one taken per request. The
// registry keeps one bucket per agent (a RateLimiter keyed by session and agent), so one agent
// spending its burst never slows another, and one per session for joins; the HTTP layer one per
// client address (AddressRateLimiter). RateLimiter is not thread-safe (the registry's lock
// guards it); AddressRateLimiter is.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include "core/mutex.h"

namespace bionic::gateway {

struct RateOptions {
  double rate_per_s = 10.0;  // tokens added per second
  double burst = 20.0;       // tokens held at most; a new bucket starts full

  // Whether the options can be used; otherwise false, with "RateOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

class TokenBucket {
 public:
  // Full at `now_ms`.
  TokenBucket(const RateOptions& options, int64_t now_ms)
      : tokens_(options.burst), at_ms_(now_ms) {}
  // Refills for the time since the last call, then takes one token: false when none is left.
  bool Take(const RateOptions& options, int64_t now_ms);
  // What Take would hold after refilling, without taking.
  double Available(const RateOptions& options, int64_t now_ms) const;

 private:
  double tokens_;
  int64_t at_ms_;
};

// One bucket per key, made full at its first request. Keys are whatever the caller bounds (the
// registry's agents, themselves bounded by max_agents); Forget drops one.
class RateLimiter {
 public:
  explicit RateLimiter(const RateOptions& options) : options_(options) {}
  bool Take(const std::string& key, int64_t now_ms);
  void Forget(const std::string& key) { buckets_.erase(key); }
  size_t keys() const { return buckets_.size(); }
  const RateOptions& options() const { return options_; }

 private:
  RateOptions options_;
  std::map<std::string, TokenBucket> buckets_;
};

// One bucket per client address, for requests the HTTP layer cannot tie to an agent. The table
// is bounded: when full, addresses whose bucket has refilled are forgotten first, and a new
// address finding it still full is refused.
class AddressRateLimiter {
 public:
  static constexpr size_t kMaxAddresses = 4096;
  explicit AddressRateLimiter(const RateOptions& options) : options_(options) {}
  // Takes one token; false when the address has none left.
  bool Take(const std::string& address, int64_t now_ms);
  // Without taking: would Take fail?
  bool Empty(const std::string& address, int64_t now_ms) const;

 private:
  const RateOptions options_;
  mutable Mutex mutex_;
  std::map<std::string, TokenBucket> buckets_ GUARDED_BY(mutex_);
};

}  // namespace bionic::gateway
