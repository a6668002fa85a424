// A token bucket per client address for the requests that change something (http.rate_limit_*):
// `burst` at once, then `per_second`; beyond, a 429 with the seconds until the next one is due.
// The time is passed in, so the arithmetic is testable without a clock.
#pragma once

#include <cstddef>
#include <mutex>
#include <string>
#include <unordered_map>

namespace vergence::api {

class RateLimiter {
 public:
  static constexpr std::size_t kMaxClients = 4096;  // beyond: idle buckets are forgotten first

  // per_second 0: no limit.
  RateLimiter(double per_second, double burst);

  struct Decision {
    bool allowed = true;
    double retry_after_s = 0;  // when refused: until one request is allowed again
  };
  Decision take(const std::string& client, double now_s);
  bool enabled() const { return per_second_ > 0; }
  double perSecond() const { return per_second_; }

 private:
  struct Bucket {
    double tokens;
    double updated_s;
  };
  void forgetIdle(double now_s);

  const double per_second_;
  const double burst_;
  std::mutex mutex_;
  std::unordered_map<std::string, Bucket> buckets_;
  Bucket overflow_;  // shared by every client once kMaxClients are busy at once
};

}  // namespace vergence::api
