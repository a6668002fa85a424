// HTTP requests answered, by status code, for /metrics; fed by the server's logger hook.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>

namespace vergence::api {

class RequestCounters {
 public:
  void count(int status);
  // Status code -> requests answered with it (codes 100..599).
  std::map<int, std::uint64_t> snapshot() const;

 private:
  std::array<std::atomic<std::uint64_t>, 500> by_status_{};
};

}  // namespace vergence::api
