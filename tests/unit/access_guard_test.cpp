// The access guard on requests made in the test (no socket): the rate limit applies to
// clients on other machines and never to loopback ones, with 429, Retry-After and a count.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "vergence/api/access_guard.hpp"

namespace vergence::api {
namespace {

using Result = httplib::Server::HandlerResponse;

class Guarded : public ::testing::Test {
 protected:
  Guarded() : router_(server_, &counters_) {
    router_.add(Method::Post, "/api/recenter", {}, [](const httplib::Request&, httplib::Response&) {});
    router_.add(Method::Get, "/api/status", {}, [](const httplib::Request&, httplib::Response&) {});
  }
  AccessGuard guard(double per_second, double burst) {
    HttpConfig http;
    http.rate_limit_per_s = per_second;
    http.rate_limit_burst = burst;
    return AccessGuard(http, router_, counters_, "headbox", "");
  }
  static httplib::Request from(const std::string& address, const std::string& method = "POST",
                               const std::string& path = "/api/recenter") {
    httplib::Request req;
    req.method = method;
    req.path = path;
    req.remote_addr = address;
    req.set_header("Host", "127.0.0.1:8080");
    return req;
  }
  httplib::Server server_;
  RequestCounters counters_;
  Router router_;
};

TEST_F(Guarded, ChangesFromAnotherMachineBeyondTheRateAre429WithRetryAfter) {
  AccessGuard g = guard(0.001, 3);  // one more every 1000 s: nothing refills during the test
  for (int i = 0; i < 3; ++i) {
    httplib::Response res;
    EXPECT_EQ(g.check(from("192.0.2.7"), res), Result::Unhandled) << i;
  }
  httplib::Response refused;
  ASSERT_EQ(g.check(from("192.0.2.7"), refused), Result::Handled);
  EXPECT_EQ(refused.status, 429);
  EXPECT_EQ(nlohmann::json::parse(refused.body)["error"], "too many requests");
  EXPECT_GE(std::stoi(refused.get_header_value("Retry-After")), 1);
  EXPECT_EQ(counters_.rateLimitedCount(), 1u);
  httplib::Response other;
  EXPECT_EQ(g.check(from("192.0.2.8"), other), Result::Unhandled) << "another client has its own budget";
  httplib::Response look;
  EXPECT_EQ(g.check(from("192.0.2.7", "GET", "/api/status"), look), Result::Unhandled) << "looking is not limited";
}

TEST_F(Guarded, LoopbackClientsAreNeverLimited) {
  AccessGuard g = guard(0.001, 3);
  for (const char* address : {"127.0.0.1", "127.0.0.5", "::1", "::ffff:127.0.0.1"}) {
    for (int i = 0; i < 10; ++i) {
      httplib::Response res;
      EXPECT_EQ(g.check(from(address), res), Result::Unhandled) << address << " " << i;
    }
  }
  EXPECT_EQ(counters_.rateLimitedCount(), 0u);
}

TEST_F(Guarded, ZeroTurnsTheLimitOff) {
  AccessGuard g = guard(0, 3);
  for (int i = 0; i < 20; ++i) {
    httplib::Response res;
    EXPECT_EQ(g.check(from("192.0.2.7"), res), Result::Unhandled) << i;
  }
}

}  // namespace
}  // namespace vergence::api
