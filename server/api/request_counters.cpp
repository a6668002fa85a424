// Per-status request counts without a lock (every pool thread counts); the last failure's
// text under a small lock.
#include "vergence/api/request_counters.hpp"

namespace vergence::api {

void RequestCounters::count(int status) {
  if (status >= 100 && status < 600) by_status_[static_cast<std::size_t>(status - 100)].fetch_add(1);
}

std::map<int, std::uint64_t> RequestCounters::snapshot() const {
  std::map<int, std::uint64_t> counts;
  for (std::size_t i = 0; i < by_status_.size(); ++i) {
    if (const auto n = by_status_[i].load()) counts[static_cast<int>(i) + 100] = n;
  }
  return counts;
}

void RequestCounters::handlerFailed(const std::string& context) {
  handler_failures_.fetch_add(1);
  std::lock_guard lock(last_failure_mutex_);
  last_failure_ = context;
}

std::string RequestCounters::lastFailure() const {
  std::lock_guard lock(last_failure_mutex_);
  return last_failure_;
}

}  // namespace vergence::api
