#include "gateway/rate_limiter.h"
#include "core/options_check.h"

#include <algorithm>
#include <iterator>

namespace bionic::gateway {

double TokenBucket::Available(const RateOptions& options, int64_t now_ms) const {
  // A clock that steps back refills nothing (and takes nothing back).
  const int64_t elapsed_ms = std::max<int64_t>(0, now_ms - at_ms_);
  return std::min(options.burst, tokens_ + elapsed_ms / 1000.0 * options.rate_per_s);
}

bool TokenBucket::Take(const RateOptions& options, int64_t now_ms) {
  tokens_ = Available(options, now_ms);
  at_ms_ = std::max(at_ms_, now_ms);
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

bool RateLimiter::Take(const std::string& key, int64_t now_ms) {
  return buckets_.try_emplace(key, options_, now_ms).first->second.Take(options_, now_ms);
}

bool AddressRateLimiter::Take(const std::string& address, int64_t now_ms) {
  MutexLock lock(&mutex_);
  if (buckets_.size() >= kMaxAddresses && !buckets_.count(address)) {
    for (auto it = buckets_.begin(); it != buckets_.end();) {
      it = it->second.Available(options_, now_ms) >= options_.burst ? buckets_.erase(it)
                                                                    : std::next(it);
    }
    if (buckets_.size() >= kMaxAddresses) return false;
  }
  return buckets_.try_emplace(address, options_, now_ms).first->second.Take(options_, now_ms);
}

bool AddressRateLimiter::Empty(const std::string& address, int64_t now_ms) const {
  MutexLock lock(&mutex_);
  auto found = buckets_.find(address);
  return found != buckets_.end() && found->second.Available(options_, now_ms) < 1.0;
}

bool RateOptions::IsValid(std::string* error) const {
  return OptionsCheck("RateOptions", error)
      .Positive("rate_per_s", rate_per_s)
      .AtLeast("burst", burst, 1.0)
      .ok();
}

}  // namespace bionic::gateway
