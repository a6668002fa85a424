// The access rules of CONTRACT.md "Access", run before every request is routed (httplib's
// pre-routing hook, so before the body is read): Host, then Origin, then the token, then the
// Content-Type, then the rate limit; the body (400) and the state (409) are the handlers' part.
// What a route needs is a property of its registration (Router: every non-GET route is a change).
#pragma once

#include <string>
#include <vector>

#include <httplib.h>

#include "vergence/api/rate_limiter.hpp"
#include "vergence/api/request_counters.hpp"
#include "vergence/api/router.hpp"
#include "vergence/config/config.hpp"

namespace vergence::api {

class AccessGuard {
 public:
  // `machine_name`: this host's name as gethostname gives it (a Host naming it is allowed).
  AccessGuard(const HttpConfig& http, const Router& router, RequestCounters& counters, std::string machine_name,
              std::string web_root);

  // Handled after answering a refusal (or a CORS preflight); Unhandled lets the request on.
  httplib::Server::HandlerResponse check(const httplib::Request& req, httplib::Response& res);

  // This machine's host name (gethostname), or empty.
  static std::string machineName();

 private:
  void refuse(const httplib::Request& req, httplib::Response& res, int status, const std::string& error,
              const std::string& detail, bool login_page);
  bool originAllowed(const std::string& origin_text, const std::string& host_text) const;
  bool corsOrigin(const std::string& origin_text) const;

  std::string token_;
  bool protect_viewing_;
  std::vector<std::string> host_names_;
  std::vector<std::string> allowed_origins_;  // canonical form
  std::vector<std::string> cors_origins_;     // canonical form
  const Router& router_;
  RequestCounters& counters_;
  std::string web_root_;
  RateLimiter limiter_;
};

}  // namespace vergence::api
