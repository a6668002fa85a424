// Token buckets keyed by client address, bounded in number.
#include "vergence/api/rate_limiter.hpp"

#include <algorithm>

namespace vergence::api {

RateLimiter::RateLimiter(double per_second, double burst)
    : per_second_(per_second), burst_(std::max(1.0, burst)), overflow_{burst_, 0} {}

void RateLimiter::forgetIdle(double now_s) {
  // A bucket that has refilled completely carries no information: dropping it changes nothing.
  for (auto it = buckets_.begin(); it != buckets_.end();) {
    if (it->second.tokens + (now_s - it->second.updated_s) * per_second_ >= burst_) {
      it = buckets_.erase(it);
    } else {
      ++it;
    }
  }
}

RateLimiter::Decision RateLimiter::take(const std::string& client, double now_s) {
  if (per_second_ <= 0) return {};
  std::lock_guard lock(mutex_);
  auto it = buckets_.find(client);
  if (it == buckets_.end()) {
    if (buckets_.size() >= kMaxClients) forgetIdle(now_s);
    if (buckets_.size() < kMaxClients) it = buckets_.emplace(client, Bucket{burst_, now_s}).first;
  }
  Bucket& bucket = it != buckets_.end() ? it->second : overflow_;
  bucket.tokens = std::min(burst_, bucket.tokens + std::max(0.0, now_s - bucket.updated_s) * per_second_);
  bucket.updated_s = std::max(bucket.updated_s, now_s);
  // A whole request is due when the refill reaches one, up to rounding in the seconds' sum
  // (100.1 - 100.0 is 0.09999999999999432).
  if (bucket.tokens >= 1 - 1e-9) {
    bucket.tokens = std::max(0.0, bucket.tokens - 1);
    return {};
  }
  return {false, (1 - bucket.tokens) / per_second_};
}

}  // namespace vergence::api
