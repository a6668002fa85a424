// Lock-free counting of long-lived clients against their cap.
#include "vergence/api/client_limiter.hpp"

namespace vergence::api {

ClientLimiter::Lease ClientLimiter::tryAcquire() {
  int current = active_.load();
  do {
    if (current >= limit_) {
      refused_.fetch_add(1);
      return nullptr;
    }
  } while (!active_.compare_exchange_weak(current, current + 1));
  served_.fetch_add(1);
  // The deleter gives the place back; the pointer itself carries nothing.
  return Lease(this, [](ClientLimiter* self) { self->active_.fetch_sub(1); });
}

}  // namespace vergence::api
